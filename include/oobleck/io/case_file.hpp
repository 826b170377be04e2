// The case-file loader: TOML text and --set overrides → validated CaseParameters, and back
// (flattened key list, complete TOML). Not the parameter struct itself: see io/parameters.hpp.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "oobleck/io/parameters.hpp"

namespace oobleck {

// A resolved case-file value: booleans, integers, floats, strings (paths and enumerations).
using ParameterValue = std::variant<bool, long, double, std::string>;

// Reads a TOML case file, applies --set overrides ("flow.shear_rate=0.1",
// "integrator.method=euler", "name=foo"), validates every key, resolves relative paths.
// Rules (all failures throw InputError with a one-line message):
//  - unknown keys or sections name file:line and list the accepted keys of that section;
//  - a wrong type names file:line, the key and the expected type (integers are accepted
//    where a float is expected); an out-of-range value names the accepted range; an
//    enumeration value not accepted lists the accepted values;
//  - [flow] needs exactly one of shear_rate (rate control) and stress (stress control);
//  - [system] needs either configuration (which must exist) or both n and phi;
//  - an override's value is read with TOML value syntax, else as a bare string; it is
//    validated like the file's, and its errors are located at "--set KEY=VALUE". An override
//    of shear_rate/stress (configuration/n, phi) replaces the file's alternative, so
//    "--set flow.stress=1" switches a rate-controlled case to stress control.
//  - relative paths in the file (system.configuration, output.dir) resolve against the case
//    file's folder; relative paths given by --set resolve against the working directory.
//  - name defaults to the case file's stem ("case" if the origin has none).
CaseParameters load_case(const std::filesystem::path& file, const std::vector<std::string>& overrides = {});

// Same from TOML text (tests; parameters stored in a run file). `origin` names the text in
// messages and is the file whose folder relative paths resolve against.
CaseParameters parse_case(std::string_view toml_text, const std::filesystem::path& origin,
                          const std::vector<std::string>& overrides = {});

// Every key with its resolved value, dotted names, in the fixed order of interface.md
// ("name", "system.configuration", ..., "output.dir"), defaults filled in and kt resolved
// to 0.5 kn when absent. Paths are strings; an empty path means "not given" (generate the
// configuration; default output folder). Numeric keys without a value are not listed:
// integrator.dt when absent, the unused one of flow.shear_rate / flow.stress, and
// system.n / system.phi when a configuration file is given.
std::vector<std::pair<std::string, ParameterValue>> flatten(const CaseParameters& parameters);

// A complete, commented case file that parse_case/load_case read back to the same
// parameters (same flatten(), same optional-ness of kt and dt: absent ones are comments).
std::string to_toml(const CaseParameters& parameters);

// Whether `dotted` ("flow.shear_rate", "name", a contact law's "contact.kr") is a key of the case schema.
bool is_case_key(std::string_view dotted);

// `--set KEY="PATH"` with the path as a TOML string, so it reads back byte for byte (restart sets
// system.configuration to its run file: a bare path with a trailing space or quotes did not).
// InputError naming `what` and the path when it is not UTF-8 text, which a case cannot hold.
std::string path_override(std::string_view dotted, const std::filesystem::path& path, std::string_view what);

// Any text as a TOML basic string that reads back to the same text (quotes, backslashes and
// control characters escaped): --set values, the stored case. One quoting for every writer.
std::string toml_quoted(std::string_view s);

}  // namespace oobleck
