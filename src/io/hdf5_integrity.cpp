// Byte-level checks and repairs for libhdf5 1.10.8: global heap collections (where
// variable-length strings live) and the superblock checksum of file images.
#include "hdf5_integrity.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <fstream>
#include <string>
#include <system_error>
#include <vector>

namespace oobleck::hdf5 {

namespace fs = std::filesystem;

namespace {

constexpr std::size_t kBlockBytes = std::size_t{1} << 20;  // the file is scanned in blocks of this size

// Little-endian unsigned integer of `bytes` bytes.
std::uint64_t decode_le(const unsigned char* p, std::size_t bytes) {
  std::uint64_t v = 0;
  for (std::size_t k = bytes; k-- > 0;) v = (v << 8) | p[k];
  return v;
}

// Walks one global heap collection at `at` (signature "GCOL" already seen) as libhdf5 1.10
// does: true if every object advances within the collection. A zero-size free-space object
// (a zeroed block) makes libhdf5 loop forever; an oversized one makes it read past the end.
bool global_heap_collection_well_formed(std::ifstream& in, std::uint64_t at, std::uint64_t file_size,
                                        std::size_t length_size) {
  const std::size_t header = 16, object_header = 16;  // both 8-aligned for 8-byte lengths
  std::array<unsigned char, 16> head{};
  in.clear();
  in.seekg(static_cast<std::streamoff>(at));
  if (!in.read(reinterpret_cast<char*>(head.data()), 16)) return false;
  if (head[4] != 1) return true;  // not a collection libhdf5 would accept: it refuses it itself
  const std::uint64_t size = decode_le(head.data() + 8, length_size);
  if (size < header || size > file_size - at || size > (std::uint64_t{1} << 32)) return false;
  std::vector<unsigned char> collection(size);
  in.seekg(static_cast<std::streamoff>(at));
  if (!in.read(reinterpret_cast<char*>(collection.data()), static_cast<std::streamsize>(size))) return false;
  std::uint64_t p = header;
  while (p < size) {
    if (p + object_header > size) break;  // a tail too short for an object: free space
    const std::uint64_t index = decode_le(collection.data() + p, 2);
    const std::uint64_t object_size = decode_le(collection.data() + p + 8, length_size);
    if (object_size > size) return false;
    const std::uint64_t need = index > 0 ? object_header + ((object_size + 7) & ~std::uint64_t{7}) : object_size;
    if (need < object_header || need > size - p) return false;
    p += need;
  }
  return true;
}

}  // namespace

// Every global heap collection in the file (where variable-length strings live) well formed?
// "GCOL" inside other data is checked too: a false alarm refuses the strings, never hangs.
bool global_heaps_well_formed(const fs::path& file, std::size_t length_size) {
  std::ifstream in(file, std::ios::binary);
  std::error_code ec;
  const std::uint64_t file_size = fs::file_size(file, ec);
  if (!in || ec || length_size < 2 || length_size > 8) return false;
  const std::string signature = "GCOL";
  std::vector<std::uint64_t> found;
  std::string block(kBlockBytes + 3, '\0');
  std::uint64_t offset = 0;  // of block[0] in the file
  std::size_t kept = 0;      // bytes carried over from the previous block
  for (;;) {
    in.read(block.data() + kept, static_cast<std::streamsize>(kBlockBytes));
    const std::size_t filled = kept + static_cast<std::size_t>(in.gcount());
    for (std::size_t at = block.find(signature); at != std::string::npos && at + 4 <= filled;
         at = block.find(signature, at + 1))
      found.push_back(offset + at);
    if (in.gcount() == 0 || !in) break;
    kept = std::min<std::size_t>(3, filled);
    std::copy(block.begin() + static_cast<std::ptrdiff_t>(filled - kept),
              block.begin() + static_cast<std::ptrdiff_t>(filled), block.begin());
    std::fill(block.begin() + static_cast<std::ptrdiff_t>(kept), block.end(), '\0');
    offset += filled - kept;
  }
  for (const std::uint64_t at : found)
    if (at + 16 > file_size || !global_heap_collection_well_formed(in, at, file_size, length_size)) return false;
  return true;
}

namespace {

std::uint32_t rotate(std::uint32_t x, int k) { return (x << k) | (x >> (32 - k)); }

// Bob Jenkins' lookup3 hashlittle, as HDF5's H5_checksum_lookup3 (initval 0).
std::uint32_t lookup3(const unsigned char* k, std::size_t length) {
  std::uint32_t a, b, c;
  a = b = c = 0xdeadbeef + static_cast<std::uint32_t>(length);
  auto word = [](const unsigned char* p, std::size_t bytes) {
    std::uint32_t v = 0;
    for (std::size_t i = 0; i < bytes; ++i) v += static_cast<std::uint32_t>(p[i]) << (8 * i);
    return v;
  };
  while (length > 12) {
    a += word(k, 4), b += word(k + 4, 4), c += word(k + 8, 4);
    a -= c, a ^= rotate(c, 4), c += b;
    b -= a, b ^= rotate(a, 6), a += c;
    c -= b, c ^= rotate(b, 8), b += a;
    a -= c, a ^= rotate(c, 16), c += b;
    b -= a, b ^= rotate(a, 19), a += c;
    c -= b, c ^= rotate(b, 4), b += a;
    length -= 12, k += 12;
  }
  if (length == 0) return c;
  a += word(k, std::min<std::size_t>(length, 4));
  if (length > 4) b += word(k + 4, std::min<std::size_t>(length - 4, 4));
  if (length > 8) c += word(k + 8, length - 8);
  c ^= b, c -= rotate(b, 14);
  a ^= c, a -= rotate(c, 11);
  b ^= a, b -= rotate(a, 25);
  c ^= b, c -= rotate(b, 16);
  a ^= c, a -= rotate(c, 4);
  b ^= a, b -= rotate(a, 14);
  c ^= b, c -= rotate(b, 24);
  return c;
}

}  // namespace

std::size_t file_length_size(hid_t object) {
  const hid_t file = H5Iget_file_id(object);
  if (file < 0) return 0;
  const hid_t fcpl = H5Fget_create_plist(file);
  std::size_t address_size = 0, length_size = 0;
  if (fcpl < 0 || H5Pget_sizes(fcpl, &address_size, &length_size) < 0) length_size = 0;
  if (fcpl >= 0) H5Pclose(fcpl);
  H5Fclose(file);
  return length_size;
}

void repair_superblock_checksum(std::string& image) {
  static const std::string signature = "\x89HDF\r\n\x1a\n";
  if (image.size() < 12 || image.compare(0, 8, signature) != 0) return;
  const auto* bytes = reinterpret_cast<const unsigned char*>(image.data());
  if (bytes[8] != 2 && bytes[8] != 3) return;
  const std::size_t covered = 12 + 4 * std::size_t{bytes[9]};  // up to the checksum: 4 addresses
  if (image.size() < covered + 4) return;
  const std::uint32_t sum = lookup3(bytes, covered);
  for (int i = 0; i < 4; ++i) image[covered + i] = static_cast<char>((sum >> (8 * i)) & 0xff);
}

}  // namespace oobleck::hdf5
