// Fuzzes the recording reader: bytes -> Recording, the way `endure render` and `endure view`
// read a .rec file. Bad bytes must end in InputError; anything else is a bug. A decoded
// recording must be writable again, and writing is stable: encode(decode(encode(decode(x))))
// equals encode(decode(x)) byte for byte (the first pass normalises the header JSON's layout).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "endure/core/errors.hpp"
#include "endure/io/recording.hpp"

namespace {

std::string encode(const endure::Recording& rec) {
  endure::RecordingWriter writer(rec.meta);
  for (const endure::RecordingFrame& f : rec.frames) writer.add_frame(f);
  return writer.bytes();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  endure::Recording rec;
  try {
    rec = endure::parse_recording(bytes, "fuzz.rec");
  } catch (const endure::InputError&) {
    return 0;
  }
  const std::string once = encode(rec);
  const std::string twice = encode(endure::parse_recording(once, "re-encoded"));
  if (once != twice) std::abort();
  return 0;
}
