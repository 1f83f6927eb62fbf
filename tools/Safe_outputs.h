// The outputs of one run of the tool: an output folder and a JSON report, written all or nothing and
// never over anything the user did not ask the tool to write.
//
// Rules (checked before any computation, again at commit time):
// - paths are normalized first (absolute, `.`/`..`, trailing slashes, symbolic links resolved);
// - an input of the run may not be the JSON file nor lie inside the output folder;
// - an existing output folder is accepted when it is empty or a previous output of this tool (it holds
//   the manifest `.manifold_splines_output` and nothing the manifest does not list); otherwise only
//   with --overwrite, and then its other contents are kept;
// - files are first written to a hidden staging place (a sibling of a new folder, or inside an existing
//   one) and renamed into place at the end; the staging place is removed on failure, on SIGINT, SIGTERM
//   or SIGHUP, and by a later run when the process that made it is gone (SIGKILL).
#ifndef MANIFOLD_SPLINES_TOOL_SAFE_OUTPUTS_H
#define MANIFOLD_SPLINES_TOOL_SAFE_OUTPUTS_H

#include <CGAL/Manifold_splines/Exceptions.h>

#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <random>
#include <set>
#include <string>
#include <thread>
#include <vector>

namespace ms_tool {

namespace fs = std::filesystem;

/// what one run reads and writes, as given on the command line
struct Output_request
{
  std::string command;              ///< the sub-command, recorded in the manifest
  std::string folder;               ///< --output ("" = none)
  std::string json;                 ///< --json ("" = none)
  bool overwrite = false;           ///< --overwrite: write into a folder that holds other files
  std::vector<std::string> inputs;  ///< every file the run reads
};

namespace safe_outputs_detail {

inline const char* manifest_name() { return ".manifold_splines_output"; }
inline const char* staging_tag() { return ".manifold_splines-tmp-"; }

// Paths to remove if the process is interrupted; emptied as they are committed.
class Cleanup_registry
{
public:
  static Cleanup_registry& instance()
  {
    static Cleanup_registry r;
    return r;
  }
  void add(const fs::path& p)
  {
    std::lock_guard<std::mutex> l(m_);
    paths_.insert(p);
  }
  void remove(const fs::path& p)
  {
    std::lock_guard<std::mutex> l(m_);
    paths_.erase(p);
  }
  // Removes everything registered, deepest first (created parent folders come last).
  void clean()
  {
    std::lock_guard<std::mutex> l(m_);
    for(auto it = paths_.rbegin(); it != paths_.rend(); ++it) {
      std::error_code ec;
      if(fs::is_directory(*it, ec) && !fs::is_empty(*it, ec) && it->filename().string().find(staging_tag()) ==
                                                                      std::string::npos)
        continue; // a created parent folder that is no longer empty is not ours alone any more
      for(int attempt = 0; attempt < 3 && fs::exists(*it, ec); ++attempt) fs::remove_all(*it, ec);
    }
    paths_.clear();
  }

private:
  std::mutex m_;
  std::set<fs::path> paths_;
};

// Absolute, without `.`/`..`/trailing separators, symbolic links of the existing part resolved.
inline fs::path normalized(const std::string& p, const char* what)
{
  if(p.find('\0') != std::string::npos) throw CGAL::Manifold_splines::Invalid_input(std::string(what) + ": bad path");
  std::error_code ec;
  fs::path r = fs::weakly_canonical(fs::absolute(fs::path(p)), ec);
  if(ec) throw CGAL::Manifold_splines::Invalid_input(std::string(what) + " '" + p + "': " + ec.message());
  r = r.lexically_normal();
  while(!r.has_filename() && r.has_relative_path()) r = r.parent_path();
  return r;
}

inline bool is_inside(const fs::path& p, const fs::path& folder)
{
  auto f = folder.begin(), q = p.begin();
  for(; f != folder.end(); ++f, ++q)
    if(q == p.end() || *f != *q) return false;
  return true;
}

inline bool process_alive(long pid)
{
  if(pid <= 0) return false;
  return ::kill(pid_t(pid), 0) == 0 || errno == EPERM;
}

// The pid in a staging name `<prefix><pid>-<random>`, or -1.
inline long staging_pid(const std::string& name, const std::string& prefix)
{
  if(name.compare(0, prefix.size(), prefix) != 0) return -1;
  const std::string rest = name.substr(prefix.size());
  const std::size_t dash = rest.find('-');
  if(dash == 0 || dash == std::string::npos || rest.find_first_not_of("0123456789") != dash) return -1;
  return std::strtol(rest.substr(0, dash).c_str(), nullptr, 10);
}

// Removes the staging places of this tool left in `dir` by processes that are gone (killed runs), and
// the empty `.<name>.tmp-<digits>` folders of earlier versions.
inline void remove_stale_staging(const fs::path& dir, const std::string& prefix, const std::string& old_prefix)
{
  std::error_code ec;
  if(!fs::is_directory(dir, ec)) return;
  for(fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const long pid = staging_pid(name, prefix);
    std::error_code ec2;
    if(pid > 0 && !process_alive(pid)) fs::remove_all(it->path(), ec2);
    else if(!old_prefix.empty() && name.compare(0, old_prefix.size(), old_prefix) == 0 &&
            name.find_first_not_of("0123456789", old_prefix.size()) == std::string::npos &&
            fs::is_directory(it->path(), ec2) && fs::is_empty(it->path(), ec2))
      fs::remove(it->path(), ec2);
  }
}

inline std::string unique_suffix()
{
  std::random_device rd;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%ld-%08x", long(::getpid()), unsigned(rd()));
  return buf;
}

// The nearest existing ancestor of `p` (or `p` itself), which must be a writable folder: probed by
// creating and removing a file there.
inline void require_writable_location(const fs::path& p, const std::string& what)
{
  std::error_code ec;
  fs::path a = p;
  while(!fs::exists(a, ec) && a.has_relative_path()) a = a.parent_path();
  if(!fs::is_directory(a, ec))
    throw CGAL::Manifold_splines::Invalid_input(what + ": '" + a.string() + "' is not a folder");
  const fs::path probe = a / (std::string(staging_tag()) + unique_suffix());
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0600);
  if(fd < 0)
    throw CGAL::Manifold_splines::Invalid_input(what + ": cannot write in '" + a.string() + "': " +
                                                std::strerror(errno));
  ::close(fd);
  ::unlink(probe.c_str());
}

// An exclusive lock on a folder for the time of a commit: concurrent runs commit one after the other.
class Folder_lock
{
public:
  explicit Folder_lock(const fs::path& dir) : fd_(::open(dir.c_str(), O_RDONLY | O_DIRECTORY))
  {
    if(fd_ >= 0) ::flock(fd_, LOCK_EX);
  }
  ~Folder_lock()
  {
    if(fd_ >= 0) ::close(fd_);
  }
  Folder_lock(const Folder_lock&) = delete;
  Folder_lock& operator=(const Folder_lock&) = delete;

private:
  int fd_;
};

} // namespace safe_outputs_detail

namespace safe_outputs_detail {

inline int& interrupt_pipe() // write end of the pipe the signal handler writes the signal number to
{
  static int fd = -1;
  return fd;
}

extern "C" inline void on_interrupt(int sig)
{
  // async-signal-safe: only a write; the cleanup runs in the thread that reads the pipe
  const unsigned char c = static_cast<unsigned char>(sig);
  const ssize_t r = ::write(interrupt_pipe(), &c, 1);
  (void)r;
}

} // namespace safe_outputs_detail

/// Handles SIGINT, SIGTERM and SIGHUP (those the caller does not ignore): the handler, which may run in
/// any thread (libraries start threads of their own before `main()`), wakes a dedicated thread that
/// removes the staging places of the run and exits with 128 + the signal. Called once, early in `main()`.
inline void install_interrupt_cleanup()
{
  int fds[2];
  if(::pipe(fds) != 0) return; // no cleanup on signals, but no other change either
  ::fcntl(fds[0], F_SETFD, FD_CLOEXEC);
  ::fcntl(fds[1], F_SETFD, FD_CLOEXEC);
  safe_outputs_detail::interrupt_pipe() = fds[1];
  const int read_end = fds[0];
  std::thread([read_end] {
    unsigned char sig = 0;
    while(::read(read_end, &sig, 1) != 1)
      if(errno != EINTR) return;
    safe_outputs_detail::Cleanup_registry::instance().clean();
    std::_Exit(128 + sig);
  }).detach();
  for(int sig : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction current;
    // a signal the caller ignores (nohup, a background job of a shell) stays ignored
    if(sigaction(sig, nullptr, &current) != 0 || current.sa_handler == SIG_IGN) continue;
    struct sigaction a;
    std::memset(&a, 0, sizeof a);
    a.sa_handler = safe_outputs_detail::on_interrupt;
    sigemptyset(&a.sa_mask);
    a.sa_flags = SA_RESTART;
    sigaction(sig, &a, nullptr);
  }
}

/// The output folder and JSON report of one run (see the rules at the top of this file).
class Run_outputs
{
public:
  /// checks the request (throws `Invalid_input` naming the problem) and removes stale staging places
  explicit Run_outputs(Output_request r) : request_(std::move(r))
  {
    namespace D = safe_outputs_detail;
    for(const std::string& in : request_.inputs) inputs_.push_back(D::normalized(in, "input"));
    if(!request_.folder.empty()) {
      folder_ = D::normalized(request_.folder, "--output");
      D::remove_stale_staging(folder_.parent_path(), "." + folder_.filename().string() + D::staging_tag(),
                              "." + folder_.filename().string() + ".tmp-");
      D::remove_stale_staging(folder_, D::staging_tag(), "");
      check_folder(true);
      D::require_writable_location(folder_, "--output '" + request_.folder + "'");
    }
    if(!request_.json.empty()) {
      json_ = D::normalized(request_.json, "--json");
      D::remove_stale_staging(json_.parent_path(), "." + json_.filename().string() + D::staging_tag(), "");
      check_json();
    }
  }

  ~Run_outputs() { discard(); }
  Run_outputs(const Run_outputs&) = delete;
  Run_outputs& operator=(const Run_outputs&) = delete;

  /// `true` when an output folder was requested
  bool enabled() const { return !folder_.empty(); }

  /// Path where the file `name` of the output folder is to be written (in the staging place, made on
  /// first use).
  std::string file(const std::string& name)
  {
    if(name.empty() || name.find('/') != std::string::npos || name == safe_outputs_detail::manifest_name())
      throw CGAL::Manifold_splines::Error("internal: bad output file name '" + name + "'");
    make_staging();
    written_.insert(name);
    return (staging_ / name).string();
  }

  /// Writes the report (when --json was given) and the output folder (when --output was given), or
  /// nothing if either fails.
  void commit(const nlohmann::json& report)
  {
    fs::path json_tmp;
    if(!json_.empty() && json_inside_folder()) {
      if(written_.count(json_.filename().string()))
        throw CGAL::Manifold_splines::Invalid_input("--json '" + request_.json + "' names one of the output files");
      write_json(fs::path(file(json_.filename().string())), report);
    } else if(!json_.empty()) {
      json_tmp = stage_json(report);
    }
    if(enabled()) {
      make_staging(); // a requested folder exists after a successful run, even with no file in it
      commit_folder();
    }
    if(!json_tmp.empty()) {
      fs::rename(json_tmp, json_);
      safe_outputs_detail::Cleanup_registry::instance().remove(json_tmp);
      json_tmp_.clear();
    }
  }

  /// Writes only the report (a failed run that still documents itself); the other outputs are dropped.
  void commit_report_only(const nlohmann::json& report)
  {
    discard();
    if(json_.empty()) return;
    if(json_inside_folder()) { // the folder then holds the report alone
      write_json(fs::path(file(json_.filename().string())), report);
      commit_folder();
      return;
    }
    const fs::path tmp = stage_json(report);
    fs::rename(tmp, json_);
    safe_outputs_detail::Cleanup_registry::instance().remove(tmp);
    json_tmp_.clear();
    created_.clear();
  }

private:
  bool json_inside_folder() const { return !folder_.empty() && json_.parent_path() == folder_; }

  // What an existing --output may be; `upfront`: before the run (else at commit, under the lock).
  void check_folder(bool upfront)
  {
    namespace D = safe_outputs_detail;
    using CGAL::Manifold_splines::Invalid_input;
    const std::string given = "--output '" + request_.folder + "'";
    for(const fs::path& in : inputs_)
      if(D::is_inside(in, folder_))
        throw Invalid_input(given + " holds the input '" + in.string() + "'; choose another output folder");
    std::error_code ec;
    if(!fs::exists(folder_, ec)) return;
    if(!fs::is_directory(folder_, ec)) throw Invalid_input(given + " exists and is not a folder");
    std::vector<std::string> foreign;
    previous_files_ = manifest_files(foreign);
    if(!foreign.empty() && !request_.overwrite) {
      std::string list;
      for(std::size_t i = 0; i < foreign.size() && i < 3; ++i) list += (i ? ", '" : "'") + foreign[i] + "'";
      if(foreign.size() > 3) list += " and " + std::to_string(foreign.size() - 3) + " more";
      throw Invalid_input(given + (upfront ? "" : " changed during the run: it") +
                          " holds files this tool did not write (" + list +
                          "); choose a new or empty folder, or pass --overwrite to write the outputs into it "
                          "(its other files are kept)");
    }
  }

  // The files the manifest of the existing folder lists; `foreign` gets the entries it does not list.
  std::vector<std::string> manifest_files(std::vector<std::string>& foreign) const
  {
    namespace D = safe_outputs_detail;
    std::set<std::string> listed;
    std::ifstream is(folder_ / D::manifest_name());
    if(is) {
      try {
        const nlohmann::json m = nlohmann::json::parse(is);
        if(m.value("tool", "") == "manifold_splines")
          for(const auto& f : m.at("files")) listed.insert(f.get<std::string>());
      } catch(const std::exception&) {
        listed.clear(); // not our manifest: the folder is not a previous output
      }
    }
    std::error_code ec;
    for(fs::directory_iterator it(folder_, ec), end; !ec && it != end; it.increment(ec)) {
      const std::string name = it->path().filename().string();
      if(name == D::manifest_name() && !listed.empty()) continue;
      if(D::staging_pid(name, D::staging_tag()) > 0) continue; // another run's staging
      std::error_code ec2;
      if(!listed.count(name) || !fs::is_regular_file(it->symlink_status(ec2))) foreign.push_back(name);
    }
    std::sort(foreign.begin(), foreign.end());
    return std::vector<std::string>(listed.begin(), listed.end());
  }

  void check_json()
  {
    using CGAL::Manifold_splines::Invalid_input;
    const std::string given = "--json '" + request_.json + "'";
    std::error_code ec;
    if(fs::is_directory(json_, ec)) throw Invalid_input(given + " is a folder");
    for(const fs::path& in : inputs_)
      if(in == json_ || (fs::exists(json_, ec) && fs::equivalent(in, json_, ec)))
        throw Invalid_input(given + " is an input of the run");
    if(!folder_.empty() && safe_outputs_detail::is_inside(json_, folder_) && !json_inside_folder())
      throw Invalid_input(given + " is in a sub-folder of --output; put it in the output folder itself or elsewhere");
    if(json_ == folder_) throw Invalid_input(given + " is the output folder");
    if(json_inside_folder() && json_.filename() == safe_outputs_detail::manifest_name())
      throw Invalid_input(given + " is the output folder's manifest");
    if(!json_inside_folder())
      safe_outputs_detail::require_writable_location(json_.parent_path(), given);
  }

  void make_staging()
  {
    namespace D = safe_outputs_detail;
    if(!staging_.empty()) return;
    if(folder_.empty()) throw CGAL::Manifold_splines::Error("internal: no output folder was requested");
    std::error_code ec;
    const bool exists = fs::is_directory(folder_, ec);
    if(!exists) create_parents(folder_.parent_path());
    staging_ = exists ? folder_ / (std::string(D::staging_tag()) + D::unique_suffix())
                      : folder_.parent_path() / ("." + folder_.filename().string() + D::staging_tag() + D::unique_suffix());
    D::Cleanup_registry::instance().add(staging_);
    fs::create_directory(staging_);
  }

  // Makes the missing folders above `dir`, remembering them so that a failed run removes them again.
  void create_parents(const fs::path& dir)
  {
    std::vector<fs::path> missing;
    std::error_code ec;
    for(fs::path a = dir; !fs::exists(a, ec) && a.has_relative_path(); a = a.parent_path()) missing.push_back(a);
    for(auto it = missing.rbegin(); it != missing.rend(); ++it) {
      safe_outputs_detail::Cleanup_registry::instance().add(*it);
      created_.push_back(*it);
      fs::create_directory(*it);
    }
  }

  static void write_json(const fs::path& p, const nlohmann::json& report)
  {
    std::ofstream os(p);
    os << report.dump(2) << "\n";
    os.close();
    if(!os) throw CGAL::Manifold_splines::Error("writing '" + p.string() + "' failed");
  }

  fs::path stage_json(const nlohmann::json& report)
  {
    namespace D = safe_outputs_detail;
    create_parents(json_.parent_path());
    const fs::path tmp = json_.parent_path() / ("." + json_.filename().string() + D::staging_tag() + D::unique_suffix());
    D::Cleanup_registry::instance().add(tmp);
    json_tmp_ = tmp;
    write_json(tmp, report);
    return tmp;
  }

  void commit_folder()
  {
    namespace D = safe_outputs_detail;
    nlohmann::json manifest = {{"tool", "manifold_splines"}, {"command", request_.command},
                               {"files", std::vector<std::string>(written_.begin(), written_.end())}};
    write_json(staging_ / D::manifest_name(), manifest);
    D::Folder_lock lock(folder_.parent_path());
    std::error_code ec;
    if(!fs::exists(folder_, ec) && staging_.parent_path() == folder_.parent_path()) {
      fs::rename(staging_, folder_);
    } else {
      check_folder(false);
      for(const std::string& old : previous_files_)
        if(!written_.count(old) && fs::is_regular_file(fs::symlink_status(folder_ / old, ec)))
          fs::remove(folder_ / old, ec);
      for(const std::string& name : written_) fs::rename(staging_ / name, folder_ / name);
      fs::rename(staging_ / D::manifest_name(), folder_ / D::manifest_name());
      fs::remove_all(staging_, ec);
    }
    D::Cleanup_registry::instance().remove(staging_);
    for(const fs::path& c : created_) D::Cleanup_registry::instance().remove(c);
    created_.clear();
    staging_.clear();
  }

  void discard()
  {
    namespace D = safe_outputs_detail;
    std::error_code ec;
    if(!staging_.empty()) {
      fs::remove_all(staging_, ec);
      D::Cleanup_registry::instance().remove(staging_);
      staging_.clear();
    }
    if(!json_tmp_.empty()) {
      fs::remove(json_tmp_, ec);
      D::Cleanup_registry::instance().remove(json_tmp_);
      json_tmp_.clear();
    }
    for(auto it = created_.rbegin(); it != created_.rend(); ++it) {
      if(fs::is_empty(*it, ec)) fs::remove(*it, ec);
      D::Cleanup_registry::instance().remove(*it);
    }
    created_.clear();
    written_.clear();
  }

  Output_request request_;
  std::vector<fs::path> inputs_;
  fs::path folder_, json_, staging_, json_tmp_;
  std::vector<fs::path> created_;
  std::set<std::string> written_;
  std::vector<std::string> previous_files_;
};

} // namespace ms_tool

#endif
