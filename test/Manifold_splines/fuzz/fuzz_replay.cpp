// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
//
// Replays seed corpora through the fuzz harnesses, as ordinary tests with any compiler:
// `fuzz_replay <harness> [--expect FILE] <file or folder>...` runs every file through the harness and
// fails (a crash, an uncaught exception, exit code 1) if one of them does what a fuzzer would report.
// With `--expect`, a table of lines `harness <TAB> file name <TAB> expected` also fails it when the
// first refusal of a listed file does not contain `expected` (the message must name the problem and
// where), or, for `expected` = ACCEPTED, when the file is refused. One executable holds every harness,
// so the suite compiles the package's readers and pipeline once.

#include "fuzz_field.h"
#include "fuzz_mesh_readers.h"
#include "fuzz_msp.h"
#include "fuzz_pipeline.h"
#include "fuzz_psp.h"

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <iterator>
#include <map>

namespace {

typedef int (*Harness)(const std::uint8_t*, std::size_t);

const std::map<std::string, Harness>& harnesses()
{
  static const std::map<std::string, Harness> h{{"off", &ms_fuzz::fuzz_off},       {"ply", &ms_fuzz::fuzz_ply},
                                                {"obj", &ms_fuzz::fuzz_obj},       {"stl", &ms_fuzz::fuzz_stl},
                                                {"field", &ms_fuzz::fuzz_field},   {"msp", &ms_fuzz::fuzz_msp},
                                                {"psp", &ms_fuzz::fuzz_psp},
                                                {"pipeline", &ms_fuzz::fuzz_pipeline}};
  return h;
}

} // namespace

int main(int argc, char** argv)
{
  namespace fs = std::filesystem;
  if(argc < 3 || harnesses().count(argv[1]) == 0) {
    std::cerr << "usage: fuzz_replay off|ply|obj|stl|field|msp|psp|pipeline FILE_OR_FOLDER...\n";
    return 1;
  }
  const Harness run = harnesses().at(argv[1]);
  std::map<std::string, std::string> expected;  // file name -> what its first refusal must contain
  std::vector<fs::path> files;
  for(int i = 2; i < argc; ++i) {
    if(std::string(argv[i]) == "--expect" && i + 1 < argc) {
      std::ifstream t(argv[++i]);
      std::string line;
      while(std::getline(t, line)) {
        const std::size_t a = line.find('\t'), b = line.find('\t', a + 1);
        if(line.empty() || line[0] == '#' || b == std::string::npos) continue;
        if(line.compare(0, a, argv[1]) == 0 && a == std::string(argv[1]).size())
          expected[line.substr(a + 1, b - a - 1)] = line.substr(b + 1);
      }
      continue;
    }
    if(fs::is_directory(argv[i])) {
      for(const auto& e : fs::directory_iterator(argv[i]))
        if(e.is_regular_file()) files.push_back(e.path());
    } else if(fs::is_regular_file(argv[i])) {
      files.push_back(argv[i]);
    } else {
      std::cerr << "fuzz_replay: no file or folder '" << argv[i] << "'\n";
      return 1;
    }
  }
  if(files.empty()) {
    std::cerr << "fuzz_replay: no input file\n";
    return 1;
  }
  std::sort(files.begin(), files.end());
  int failures = 0;
  std::size_t checked = 0;
  for(const fs::path& f : files) {
    std::ifstream is(f, std::ios::binary);
    const std::vector<char> bytes((std::istreambuf_iterator<char>(is)), std::istreambuf_iterator<char>());
    std::cout << argv[1] << ": " << f.filename().string() << " (" << bytes.size() << " bytes)" << std::endl;
    ms_fuzz::first_refusal().clear();
    run(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    const std::string& got = ms_fuzz::first_refusal();
    if(!got.empty()) std::cout << "  refused: " << got.substr(0, got.find_last_not_of('\n') + 1) << "\n";
    const auto e = expected.find(f.filename().string());
    if(e == expected.end()) continue;
    ++checked;
    const bool ok = e->second == "ACCEPTED" ? got.empty() : got.find(e->second) != std::string::npos;
    if(!ok) {
      std::cout << "  FAILED: expected " << (e->second == "ACCEPTED" ? "acceptance" : "a refusal naming '" + e->second + "'")
                << "\n";
      ++failures;
    }
  }
  std::cout << argv[1] << ": " << files.size() << " inputs replayed, " << checked << " expectations checked, "
            << failures << " failed\n";
  return failures == 0 ? 0 : 1;
}
