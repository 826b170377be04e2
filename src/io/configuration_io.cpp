#include "oobleck/io/configuration_io.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <numbers>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include <fmt/format.h>

#include "oobleck/geometry/starting_configuration.hpp"
#include "oobleck/io/input_file.hpp"
#include "oobleck/util/errors.hpp"

namespace oobleck {

namespace fs = std::filesystem;

namespace {

// What write_lfdem puts on the first header line: LF_DEM's generator writes the first nine
// (its `disp` is always 0), LF_DEM's reader takes the Lees-Edwards shift from `dispx`.
constexpr const char* lfdem_header_names = "np1 np2 vf lx ly lz vf1 vf2 disp dispx";
// Every name a header may have (LF_DEM maps line 1's names to line 2's values, in any order).
constexpr const char* lfdem_required_names = "np1 np2 vf lx ly lz vf1 vf2";
constexpr const char* lfdem_optional_names = "disp dispx dispy";
constexpr const char* lfdem_particle_fields = "expected 4 numbers 'x y z a'";

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    std::size_t end = i;
    while (end < line.size() && !std::isspace(static_cast<unsigned char>(line[end]))) ++end;
    if (end > i) fields.push_back(line.substr(i, end - i));
    i = end;
  }
  return fields;
}

// The whole field as a number (from_chars: locale-independent, rejects trailing junk).
bool parse_number(const std::string& field, double& value) {
  const char* first = field.data();
  const char* last = first + field.size();
  if (first < last && *first == '+') ++first;
  const auto [end, ec] = std::from_chars(first, last, value);
  return ec == std::errc{} && end == last && first != last;
}

bool is_blank(const std::string& line) {
  return std::all_of(line.begin(), line.end(), [](unsigned char c) { return std::isspace(c); });
}

// Reads lines counting them; drops a Windows '\r'.
class LineReader {
 public:
  explicit LineReader(std::istream& in) : in_(in) {}
  bool next(std::string& line) {
    if (!std::getline(in_, line)) return false;
    ++number_;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return true;
  }
  long number() const { return number_; }

 private:
  std::istream& in_;
  long number_ = 0;
};

// A configuration that fails validate() is bad input in this file.
void validate_read(const Configuration& configuration, const fs::path& file, const std::string& where = "") {
  try {
    configuration.validate();
  } catch (const std::invalid_argument& e) {
    throw InputError(file, 0, where + e.what());
  }
}

// The limits of geometry/starting_configuration.hpp, at the particle's line (`lines[i]`; none for
// HDF5: then "particle i"). A shallower overlap than the limit is normal in LF_DEM's sheared
// states: a warning on stderr says how deep.
void check_starting(const Configuration& c, const fs::path& file, const std::vector<long>& lines, long strain_line,
                    const std::string& where = "") {
  const auto line_of = [&](std::size_t i) { return i < lines.size() ? lines[i] : 0L; };
  const auto particle = [&](std::size_t i) {
    return lines.empty() ? fmt::format("{}particle {}: ", where, i) : std::string();
  };
  if (const auto problem = starting_problem(c)) {
    const bool strain = problem->reason.starts_with("Lees-Edwards");
    throw InputError(file, strain ? strain_line : line_of(problem->particle),
                     (strain ? where : particle(problem->particle)) + problem->reason);
  }
  const DeepestOverlap o = deepest_overlap(c);
  if (o.overlapping == 0) return;
  const std::string pair =
      lines.empty() ? fmt::format("particles {} and {}", o.i, o.j) : fmt::format("lines {} and {}", line_of(o.i), line_of(o.j));
  if (o.relative > kMaxStartOverlap)
    throw InputError(file, line_of(o.j),
                     fmt::format("{}{} overlap by {:.4g} = {:.3g} of their mean radius (accepted: up to {:g}; {} pairs "
                                 "overlap)",
                                 where, pair, o.depth, o.relative, kMaxStartOverlap, o.overlapping));
  std::fprintf(stderr, "oobleck: warning: %s: %zu pairs overlap, the deepest (%s) by %.4g = %.3g of their mean radius "
               "(accepted up to %g)\n",
               file.string().c_str(), o.overlapping, pair.c_str(), o.depth, o.relative, kMaxStartOverlap);
}

InputError input_error_from(const hdf5::Error& e) {
  if (e.object() == "/") return InputError(e.file(), 0, e.description());
  return InputError(e.file(), 0, "object '" + e.object() + "': " + e.description());
}

double volume_of(double radius) { return 4.0 / 3.0 * std::numbers::pi * radius * radius * radius; }

// The header values oobleck uses; shift is the Lees-Edwards displacement along x (LF_DEM's
// dispx; `disp` in files from LF_DEM's generator and older oobleck).
struct LfdemHeader {
  double np1 = 0, np2 = 0, lx = 0, ly = 0, lz = 0, shift = 0;
};

// Line 1: '#' and names, each once, from the required and optional lists; line 2: '#' and one
// number per name. A file with both disp and dispx must give the same shift in each.
LfdemHeader read_lfdem_header(LineReader& reader, const fs::path& file) {
  const auto required = split_fields(lfdem_required_names), optional = split_fields(lfdem_optional_names);
  const std::string expected_names = fmt::format("expected the LF_DEM header '# {}' (accepted names: {} {})",
                                                 lfdem_header_names, lfdem_required_names, lfdem_optional_names);
  std::string line;
  if (!reader.next(line)) throw InputError(file, 1, "file is empty, " + expected_names);
  if (line.empty() || line.front() != '#') throw InputError(file, 1, expected_names);
  const auto names = split_fields(line.substr(1));
  for (std::size_t k = 0; k < names.size(); ++k) {
    const bool known = std::ranges::find(required, names[k]) != required.end() ||
                       std::ranges::find(optional, names[k]) != optional.end();
    if (!known) throw InputError(file, 1, fmt::format("unknown name '{}', {}", names[k], expected_names));
    if (std::count(names.begin(), names.end(), names[k]) > 1)
      throw InputError(file, 1, fmt::format("name '{}' appears twice, {}", names[k], expected_names));
  }
  for (const auto& name : required)
    if (std::ranges::find(names, name) == names.end())
      throw InputError(file, 1, fmt::format("missing name '{}', {}", name, expected_names));

  const std::string expected_values =
      fmt::format("expected '# ' and {} numbers, one for each name of line 1", names.size());
  if (!reader.next(line)) throw InputError(file, 2, "file ends after the first header line, " + expected_values);
  if (line.empty() || line.front() != '#') throw InputError(file, 2, expected_values);
  const auto fields = split_fields(line.substr(1));
  if (fields.size() != names.size())
    throw InputError(file, 2, fmt::format("{}, found {} fields", expected_values, fields.size()));
  std::vector<double> values(fields.size());
  for (std::size_t k = 0; k < fields.size(); ++k)
    if (!parse_number(fields[k], values[k]) || !std::isfinite(values[k]))
      throw InputError(file, 2,
                       fmt::format("{}, {} = '{}' is not a finite number", expected_values, names[k], fields[k]));
  const auto value_of = [&](std::string_view name) -> const double* {
    const auto at = std::ranges::find(names, name);
    return at == names.end() ? nullptr : &values[static_cast<std::size_t>(at - names.begin())];
  };
  for (const char* count : {"np1", "np2"})
    if (const double n = *value_of(count); !(n >= 0 && n < 1e12 && std::floor(n) == n))
      throw InputError(file, 2, fmt::format("{} = {} is not a particle count (accepted: integer ≥ 0)", count, n));
  if (const std::string why = Box::invalid_lengths(*value_of("lx"), *value_of("ly"), *value_of("lz")); !why.empty())
    throw InputError(file, 2, why);
  if (const double* dispy = value_of("dispy"); dispy && *dispy != 0)
    throw InputError(file, 2,
                     fmt::format("dispy = {} is not supported (accepted: 0; oobleck shears along x only)", *dispy));
  const double *disp = value_of("disp"), *dispx = value_of("dispx");
  if (disp && dispx && *disp != *dispx)
    throw InputError(file, 2,
                     fmt::format("disp = {} and dispx = {} differ (both are the Lees-Edwards shift; "
                                 "accepted: equal values, or either one alone)",
                                 *disp, *dispx));
  return {*value_of("np1"), *value_of("np2"), *value_of("lx"),
          *value_of("ly"),  *value_of("lz"),  dispx ? *dispx : disp ? *disp : 0.0};
}

}  // namespace

// ---------------------------------------------------------------------------------------------

Configuration read_lfdem(const fs::path& file) {
  require_regular_file(file, "a configuration file");
  std::ifstream in(file);
  if (!in) throw InputError(file, 0, fmt::format("cannot open configuration file for reading ({})", std::strerror(errno)));
  LineReader reader(in);
  const LfdemHeader header = read_lfdem_header(reader, file);
  const auto expected_count = static_cast<std::size_t>(header.np1 + header.np2);

  Configuration configuration;
  configuration.box = Box(header.lx, header.ly, header.lz);
  configuration.strain = header.shift / header.lz;  // the Lees-Edwards shift is strain · lz
  // A header may claim more particles than the file can hold (≥ 8 bytes a line): reserve no more.
  std::error_code size_error;
  const std::uintmax_t bytes = fs::file_size(file, size_error);
  const std::size_t reservable = size_error ? 0 : static_cast<std::size_t>(bytes / 8);
  configuration.positions.reserve(std::min(expected_count, reservable));
  configuration.radii.reserve(std::min(expected_count, reservable));
  std::vector<long> lines;  // the line of each particle, for the messages of check_starting
  lines.reserve(std::min(expected_count, reservable));
  std::string line;
  while (reader.next(line)) {
    if (is_blank(line)) continue;
    const long at = reader.number();
    const auto fields = split_fields(line);
    if (fields.size() != 4) throw InputError(file, at, fmt::format("{}, found {} fields", lfdem_particle_fields, fields.size()));
    double value[4];
    for (int k = 0; k < 4; ++k)
      if (!parse_number(fields[k], value[k]))
        throw InputError(file, at, fmt::format("{}, '{}' is not a number", lfdem_particle_fields, fields[k]));
    if (configuration.size() == expected_count)
      throw InputError(file, at, fmt::format("more particle lines than np1 + np2 = {} in the header (line 2)", expected_count));
    if (!(std::isfinite(value[0]) && std::isfinite(value[1]) && std::isfinite(value[2])))
      throw InputError(file, at, fmt::format("position ({} {} {}) is not finite", fields[0], fields[1], fields[2]));
    if (!(value[3] > 0 && std::isfinite(value[3])))
      throw InputError(file, at, fmt::format("radius a = {} is out of range (accepted: > 0)", fields[3]));
    configuration.positions.emplace_back(value[0], value[1], value[2]);
    configuration.radii.push_back(value[3]);
    lines.push_back(at);
  }
  if (in.bad()) throw InputError(file, reader.number(), "read error");
  if (configuration.size() != expected_count)
    throw InputError(file, 2, fmt::format("header says np1 + np2 = {} particles, but the file has {} particle lines",
                                          expected_count, configuration.size()));
  validate_read(configuration, file);
  check_starting(configuration, file, lines, 2);
  return configuration;
}

void write_lfdem(const fs::path& file, const Configuration& configuration) {
  const Configuration& c = configuration;
  const double smallest = c.radii.empty() ? 0.0 : *std::min_element(c.radii.begin(), c.radii.end());
  std::size_t np1 = 0;
  double small_volume = 0, large_volume = 0;
  for (double a : c.radii) {
    if (a == smallest) {
      ++np1;
      small_volume += volume_of(a);
    } else {
      large_volume += volume_of(a);
    }
  }
  const double box_volume = c.box.volume();
  // fmt's "{}" is the shortest representation that reads back as the same double.
  const double shift = c.strain * c.box.lz();  // written as disp (LF_DEM's generator) and dispx (what LF_DEM reads)
  std::string text = fmt::format("# {}\n# {} {} {} {} {} {} {} {} {} {}\n", lfdem_header_names, np1, c.size() - np1,
                                 (small_volume + large_volume) / box_volume, c.box.lx(), c.box.ly(), c.box.lz(),
                                 small_volume / box_volume, large_volume / box_volume, shift, shift);
  auto out_text = std::back_inserter(text);
  for (std::size_t i = 0; i < c.size(); ++i) {
    const Vec3& x = c.positions[i];
    fmt::format_to(out_text, "{} {} {} {}\n", x.x(), x.y(), x.z(), i < c.radii.size() ? c.radii[i] : 0.0);
  }
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) throw InputError(file, 0, fmt::format("cannot open configuration file for writing ({})", std::strerror(errno)));
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  out.close();
  if (!out) throw InputError(file, 0, "cannot write configuration file");
}

// ---------------------------------------------------------------------------------------------

void write_configuration(hdf5::Group& group, const Configuration& configuration) {
  group.write("positions", configuration.positions);
  group.write("radii", configuration.radii);
  group.write_attribute("lx", configuration.box.lx());
  group.write_attribute("ly", configuration.box.ly());
  group.write_attribute("lz", configuration.box.lz());
  group.write_attribute("strain", configuration.strain);
  group.write_attribute("format", std::string(configuration_format));
}

Configuration read_configuration(const hdf5::Group& group) {
  const fs::path& file = group.file_path();
  const std::string where = group.path() + ": ";
  try {
    if (!group.has_attribute("format"))
      throw InputError(file, 0, fmt::format("{}missing attribute 'format' (accepted: '{}')", where, configuration_format));
    const std::string format = group.read_attribute_string("format");
    if (format != configuration_format)
      throw InputError(file, 0, fmt::format("{}format = '{}' is not supported (accepted: '{}')", where, format,
                                            configuration_format));
    Configuration configuration;
    configuration.positions = group.read_vec3s("positions");
    configuration.radii = group.read_doubles("radii");
    configuration.box = Box(group.read_attribute_double("lx"), group.read_attribute_double("ly"),
                            group.read_attribute_double("lz"));
    configuration.strain = group.read_attribute_double("strain");
    validate_read(configuration, file, where);
    return configuration;
  } catch (const hdf5::Error& e) {
    throw input_error_from(e);
  } catch (const std::invalid_argument& e) {  // from Box: Box::invalid_lengths
    throw InputError(file, 0, where + e.what());
  }
}

void write_configuration_hdf5(const fs::path& file, const Configuration& configuration) {
  hdf5::File out = [&] {
    try {
      return hdf5::File::create_in_memory(file);
    } catch (const hdf5::Error& e) {
      throw input_error_from(e);  // an unwritable output path is a bad command-line value
    }
  }();
  hdf5::Group group = out.group("configuration");
  write_configuration(group, configuration);
  out.save_atomically();  // all or nothing: a full disk is an Error, not a half-written file
}

Configuration read_configuration_hdf5(const fs::path& file) {
  require_regular_file(file, "a configuration file");
  try {
    const hdf5::File in = hdf5::File::open_read_only(file);
    // A run file (oobleck run) starts a new run from its last checkpoint.
    const bool from_run = !in.exists("configuration") && in.exists("checkpoint");
    Configuration configuration = read_configuration(in.open_group(from_run ? "checkpoint" : "configuration"));
    check_starting(configuration, file, {}, 0, from_run ? "/checkpoint: " : "/configuration: ");
    return configuration;
  } catch (const hdf5::Error& e) {
    throw input_error_from(e);
  }
}

// ---------------------------------------------------------------------------------------------

namespace {

enum class ConfigurationFormat { lfdem, hdf5 };

ConfigurationFormat format_from_extension(const fs::path& file) {
  std::string extension = file.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension == ".dat" || extension == ".txt") return ConfigurationFormat::lfdem;
  if (extension == ".h5" || extension == ".hdf5") return ConfigurationFormat::hdf5;
  const std::string found = extension.empty() ? "no extension" : "extension '" + extension + "'";
  throw InputError(file, 0, fmt::format("configuration file has {} (accepted: .dat, .txt for LF_DEM text; "
                                        ".h5, .hdf5 for HDF5)", found));
}

}  // namespace

Configuration read_configuration(const fs::path& file) {
  return format_from_extension(file) == ConfigurationFormat::lfdem ? read_lfdem(file) : read_configuration_hdf5(file);
}

void write_configuration(const fs::path& file, const Configuration& configuration) {
  if (format_from_extension(file) == ConfigurationFormat::lfdem)
    write_lfdem(file, configuration);
  else
    write_configuration_hdf5(file, configuration);
}

}  // namespace oobleck
