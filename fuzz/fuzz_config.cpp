// Fuzzes Config::parse with YAML and JSON text. The first byte picks the format, the rest is the
// text. Any outcome other than a valid Config or a ConfigError is a bug: another exception type
// escapes and libFuzzer reports it, and a parsed config must survive a dump/parse round trip.
#include <cstdint>
#include <cstdlib>
#include <string>

#include <trailswarm/config.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string format = (data[0] & 1) ? "json" : "yaml";
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  trailswarm::Config config;
  try {
    config = trailswarm::Config::parse(text, format);
  } catch (const trailswarm::ConfigError&) {
    return 0;  // rejected with a message: fine
  }
  const std::string dump = config.dump();
  if (trailswarm::Config::parse(dump).dump() != dump) std::abort();  // round trip must hold
  return 0;
}
