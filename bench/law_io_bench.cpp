// Size and load time of law files, and how each format's load splits into reading the bytes
// and decoding them. Usage:
//   law_io_bench LAW ...        (.json or .bin, read by content)
//   law_io_bench --write LAW    also write LAW as .json and .bin next to /tmp and time those
// One CSV row per file: bytes, read CPU-s, decode CPU-s, total, regions.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "bench/cpu_time.h"
#include "pwa/law_binary.h"
#include "pwa/law_io.h"

namespace {

// Process CPU time (user + sys): page faults of a large allocation count as the load's cost.
double cpu_s() { return plcbc::bench::process_cpu_seconds(); }

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  std::string bytes(static_cast<std::size_t>(in.tellg()), '\0');
  in.seekg(0);
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return bytes;
}

void measure(const std::string& path) {
  const double t0 = cpu_s();
  const std::string bytes = read_bytes(path);
  const double t1 = cpu_s();
  const plcbc::PwaLaw law = plcbc::is_binary_law(bytes) ? plcbc::law_from_binary(bytes, path)
                                                        : plcbc::load_law(path);
  const double t2 = cpu_s();
  // JSON decoding goes through load_law, which reads the file again: count that read once.
  const double decode = plcbc::is_binary_law(bytes) ? t2 - t1 : t2 - t1 - (t1 - t0);
  std::printf("%s,%zu,%.3f,%.3f,%.3f,%zu\n", path.c_str(), bytes.size(), t1 - t0, decode,
              (t1 - t0) + decode, law.regions.size());
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> laws;
  bool write = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--write") write = true;
    else laws.push_back(a);
  }
  if (laws.empty()) {
    std::fprintf(stderr, "usage: law_io_bench [--write] LAW ...\n");
    return 2;
  }
  try {
    std::printf("file,bytes,read_cpu_s,decode_cpu_s,load_cpu_s,regions\n");
    for (const std::string& path : laws) {
      measure(path);
      if (!write) continue;
      const plcbc::PwaLaw law = plcbc::load_law(path);
      const std::string stem = (std::filesystem::temp_directory_path() /
                                std::filesystem::path(path).stem()).string();
      for (const std::string& out : {stem + "_bench.json", stem + "_bench.bin"}) {
        const double t0 = cpu_s();
        plcbc::save_law(law, out);
        std::printf("# wrote %s in %.3f CPU-s\n", out.c_str(), cpu_s() - t0);
        measure(out);
        std::filesystem::remove(out);
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "law_io_bench: %s\n", e.what());
    return 2;
  }
  return 0;
}
