// Shared plumbing of the command-line tool: exit codes, option checks, progress.
#ifndef MANIFOLD_SPLINES_TOOL_SUPPORT_H
#define MANIFOLD_SPLINES_TOOL_SUPPORT_H

#include <CGAL/Manifold_splines/Exceptions.h>

#include <nlohmann/json.hpp>

#include "Safe_outputs.h"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>

namespace ms_tool {

/// exit codes, documented in --help
enum Exit_code
{
  success = 0,
  invalid_input = 1,
  tolerance_not_met = 2,  ///< outputs written, the report says by how much
  unsupported_input = 2,  ///< a valid input the method cannot handle yet; nothing written
  internal_failure = 3
};

/// Stops a stage clock and records it in a JSON object of timings.
class Stage_timer
{
public:
  explicit Stage_timer(nlohmann::json& timings) : timings_(timings), start_(clock::now()), stage_(start_) {}
  /// records the time since the previous call under `name`, and prints progress on stderr
  void stage(const std::string& name)
  {
    const clock::time_point now = clock::now();
    const double s = std::chrono::duration<double>(now - stage_).count();
    timings_[name] = s;
    std::cerr << "  [" << name << "] " << s << " s\n";
    stage_ = now;
  }
  /// records the total under "total"
  void finish() { timings_["total"] = std::chrono::duration<double>(clock::now() - start_).count(); }

private:
  typedef std::chrono::steady_clock clock;
  nlohmann::json& timings_;
  clock::time_point start_, stage_;
};

/// A CLI11 check: a finite number (no trailing text) in [lo, hi]; NaN and infinities are refused.
inline CLI::Validator finite_in(double lo, double hi)
{
  std::ostringstream range;
  range << "[" << lo << ", " << hi << "]";
  return CLI::Validator(
    [lo, hi, r = range.str()](std::string& s) -> std::string {
      const char* b = s.c_str();
      char* e = nullptr;
      const long double v = std::strtold(b, &e);
      if(e == b || *e != '\0') return "'" + s + "' is not a number";
      if(!std::isfinite(v)) return "'" + s + "' is not a finite number";
      if(v < lo || v > hi) return "'" + s + "' is outside " + r;
      return std::string();
    },
    "FLOAT in " + range.str());
}

/// A CLI11 check: a whole number (digits only, no sign or trailing text) in [lo, hi].
inline CLI::Validator integer_in(unsigned long long lo, unsigned long long hi)
{
  const std::string r = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return CLI::Validator(
    [lo, hi, r](std::string& s) -> std::string {
      if(s.empty() || s.size() > 19 || s.find_first_not_of("0123456789") != std::string::npos)
        return "'" + s + "' is not a whole number >= 0";
      const unsigned long long v = std::stoull(s);
      if(v < lo || v > hi) return "'" + s + "' is outside " + r;
      return std::string();
    },
    "UINT in " + r);
}

/// The output options shared by every command: --output, --json and --overwrite.
inline void add_output_options(CLI::App* c, std::string& output, std::string& json, bool& overwrite)
{
  c->add_option("--output", output,
                "output folder, written all or nothing; an existing folder must be empty or a previous output of "
                "this tool (see --overwrite)");
  c->add_option("--json", json, "write a JSON report to this file");
  c->add_flag("--overwrite", overwrite,
              "write the outputs into an existing --output folder that holds other files (those are kept)");
}

/// Prints the validation warnings and repairs on stderr (the JSON report lists them too).
template <class Report>
void print_warnings(const Report& vr)
{
  for(const auto& w : vr.issues) std::cerr << "  warning: " << w.message << "\n";
  for(const auto& r : vr.repairs) std::cerr << "  repair: " << r << "\n";
}

} // namespace ms_tool

#endif
