// The morph file reader (metamorph extract, view) on any bytes, with the checksum not verified
// (else almost no input would reach the parser); a file that is read must replay into frames.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "frames/morph_file.h"
#include "fuzz_harness.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace metamorph;
  const std::vector<char> bytes(data, data + size);
  fuzz::expect_clean_failure_or_success([&] {
    const LoadedMorph loaded = parse_morph_file("input.morph", bytes, /*verify_checksum=*/false);
    for (const double t : {0.0, 0.5, 1.0}) loaded.frame_at(t);
  });
  return 0;
}
