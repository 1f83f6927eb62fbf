// Shared plumbing of the command-line tool: exit codes, atomic outputs, JSON files, progress.
#ifndef MANIFOLD_SPLINES_TOOL_SUPPORT_H
#define MANIFOLD_SPLINES_TOOL_SUPPORT_H

#include <CGAL/Manifold_splines/Exceptions.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <string>

namespace ms_tool {

/// exit codes, documented in --help
enum Exit_code { success = 0, invalid_input = 1, tolerance_not_met = 2, internal_failure = 3 };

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

/// All-or-nothing output folder: files go to a hidden temporary sibling of `target`, which is
/// renamed to `target` by `commit()`; if the command fails before, the temporary folder is removed
/// and `target` is untouched.
class Atomic_output_dir
{
public:
  explicit Atomic_output_dir(const std::string& target) : target_(target)
  {
    if(target_.empty()) return;
    namespace fs = std::filesystem;
    const fs::path t = fs::absolute(target_);
    if(fs::exists(t) && !fs::is_directory(t))
      throw CGAL::Manifold_splines::Invalid_input("--output '" + target_ + "' exists and is not a folder");
    std::random_device rd;
    tmp_ = t.parent_path() / ("." + t.filename().string() + ".tmp-" + std::to_string(rd()));
    fs::create_directories(tmp_);
  }
  ~Atomic_output_dir()
  {
    std::error_code ec;
    if(!tmp_.empty() && !committed_) std::filesystem::remove_all(tmp_, ec);
  }
  bool enabled() const { return !target_.empty(); }
  /// path of `name` inside the (temporary) folder
  std::string file(const std::string& name) const { return (tmp_ / name).string(); }
  /// moves the finished folder into place, replacing a previous one
  void commit()
  {
    if(target_.empty()) return;
    namespace fs = std::filesystem;
    const fs::path t = fs::absolute(target_);
    if(fs::exists(t)) fs::remove_all(t);
    fs::rename(tmp_, t);
    committed_ = true;
  }

private:
  std::string target_;
  std::filesystem::path tmp_;
  bool committed_ = false;
};

/// writes a JSON document atomically (temporary file, then rename)
inline void write_json_atomically(const std::string& filename, const nlohmann::json& j)
{
  namespace fs = std::filesystem;
  const fs::path target = fs::absolute(filename);
  if(!target.parent_path().empty()) fs::create_directories(target.parent_path());
  const fs::path tmp = target.parent_path() / ("." + target.filename().string() + ".tmp");
  {
    std::ofstream os(tmp);
    if(!os) throw CGAL::Manifold_splines::Error("cannot write '" + filename + "'");
    os << j.dump(2) << "\n";
    if(!os) throw CGAL::Manifold_splines::Error("writing '" + filename + "' failed");
  }
  fs::rename(tmp, target);
}

} // namespace ms_tool

#endif
