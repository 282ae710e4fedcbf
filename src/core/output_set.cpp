#include "smclab/core/output_set.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <set>

#include "smclab/core/error.hpp"

namespace smclab::core {

namespace fs = std::filesystem;

namespace {

/// This run's files (RunFilesScope): what was read and what is declared, resolved.
struct RunFiles {
  std::mutex mu;
  int depth = 0;
  std::set<std::string> inputs, outputs;
};
RunFiles& Files() {
  static RunFiles files;
  return files;
}

/// The path with links, `.` and `..` resolved (as far as it exists), absolute.
std::string Resolved(const std::string& path) {
  std::error_code ec;
  fs::path p = fs::weakly_canonical(fs::absolute(path, ec), ec);
  if (ec) p = fs::absolute(path, ec).lexically_normal();
  return p.string();
}

constexpr const char* kStagePrefix = ".smclab-stage.";

/// Removes what a stopped or failed writer of `dir` left (`.smclab-stage.*`): with the lock held.
void RemoveStaleStages(const std::string& dir) {
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->path().filename().string().rfind(kStagePrefix, 0) == 0) fs::remove_all(it->path(), ec);
  }
}

}  // namespace

RunFilesScope::RunFilesScope() {
  const std::lock_guard<std::mutex> g(Files().mu);
  ++Files().depth;
}

RunFilesScope::~RunFilesScope() {
  const std::lock_guard<std::mutex> g(Files().mu);
  if (--Files().depth == 0) {
    Files().inputs.clear();
    Files().outputs.clear();
  }
}

void NoteInputFile(const std::string& path, const std::string& what) {
  RunFiles& f = Files();
  const std::lock_guard<std::mutex> g(f.mu);
  if (f.depth == 0) return;
  const std::string r = Resolved(path);
  if (f.outputs.count(r) != 0) {
    throw InputError(what + " '" + path +
                     "': is also one of this run's outputs; writing it would destroy the input "
                     "(choose another output)");
  }
  f.inputs.insert(r);
}

OutputSet OutputSet::Open(const std::string& dir, const std::string& name,
                          const std::function<OutputLock()>& lock) {
  OutputSet set;
  set.name_ = name;
  set.created_ = PrepareOutputDir(dir);
  set.dir_ = Resolved(dir);
  set.created_dir_ = dir;
  try {
    set.lock_ = lock();
  } catch (...) {
    set.Release();  // a folder we created goes again
    throw;
  }
  RemoveStaleStages(dir);  // the lock is ours: no one else is staging here
  return set;
}

OutputSet OutputSet::Folder(const std::string& dir) {
  return Open(dir, dir, [&] { return OutputLock::Folder(dir); });
}

OutputSet OutputSet::Beside(const std::string& dir, const std::string& lock_file,
                            const std::string& name) {
  return Open(dir, name, [&] { return OutputLock::File(lock_file, name); });
}

OutputSet::OutputSet(OutputSet&& o) noexcept
    : dir_(std::move(o.dir_)),
      name_(std::move(o.name_)),
      created_dir_(std::move(o.created_dir_)),
      created_(o.created_),
      keep_(o.keep_),
      lock_(std::move(o.lock_)),
      targets_(std::move(o.targets_)),
      families_(std::move(o.families_)) {
  o.created_ = false;
  o.targets_.clear();
}

OutputSet& OutputSet::operator=(OutputSet&& o) noexcept {
  if (this != &o) {
    Release();
    dir_ = std::move(o.dir_);
    name_ = std::move(o.name_);
    created_dir_ = std::move(o.created_dir_);
    created_ = o.created_;
    keep_ = o.keep_;
    lock_ = std::move(o.lock_);
    targets_ = std::move(o.targets_);
    families_ = std::move(o.families_);
    o.created_ = false;
    o.targets_.clear();
  }
  return *this;
}

OutputSet::~OutputSet() { Release(); }

void OutputSet::Release() {
  {
    const std::lock_guard<std::mutex> g(Files().mu);
    for (const std::string& t : targets_) Files().outputs.erase(t);
  }
  targets_.clear();
  lock_ = OutputLock();
  std::error_code ec;
  if (created_ && !keep_) fs::remove(created_dir_, ec);  // only when still empty
  created_ = false;
}

void OutputSet::Declare(const std::string& path) {
  const std::string r = Resolved(path);
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(path, ec);
  if (!ec && fs::exists(st) && !fs::is_regular_file(fs::status(path, ec))) {
    throw InputError("output '" + path + "': exists and is " +
                     (fs::is_directory(fs::status(path, ec)) ? "a folder" : "not a regular file") +
                     "; remove it or choose another output");
  }
  if (r.rfind(dir_ + "/", 0) != 0) {
    throw InputError("output '" + path + "': not inside the output's folder '" + dir_ + "'");
  }
  if (Declared(path)) {
    throw InputError("output '" + path +
                     "': written twice by this command (two of its outputs "
                     "name the same file)");
  }
  {
    RunFiles& f = Files();
    const std::lock_guard<std::mutex> g(f.mu);
    if (f.inputs.count(r) != 0) {
      throw InputError("output '" + path +
                       "': is one of this run's inputs; writing it would "
                       "destroy the input (choose another output)");
    }
    if (f.depth > 0) f.outputs.insert(r);
  }
  targets_.push_back(r);
  // A killed writer's temporaries of this target (<path>.tmp.<pid>[.ext]): none is writing now.
  const fs::path p(r);
  const std::string stem = p.filename().string() + ".tmp.";
  for (fs::directory_iterator it(p.parent_path(), ec), end; !ec && it != end; it.increment(ec)) {
    if (it->path().filename().string().rfind(stem, 0) == 0) fs::remove(it->path(), ec);
  }
}

void OutputSet::DeclareFamily(const std::string& dir, const std::string& prefix,
                              const std::string& suffix) {
  families_.push_back({Resolved(dir), prefix, suffix});
}

void OutputSet::DeclareReplaced(const std::string& path) {
  Declare(path);
  const fs::path r(Resolved(path));
  families_.push_back({r.parent_path().string(), r.filename().string(), "", true});
}

bool OutputSet::Declared(const std::string& path) const {
  const std::string r = Resolved(path);
  return std::find(targets_.begin(), targets_.end(), r) != targets_.end();
}

std::string OutputSet::StagedPath(const std::string& stage, const std::string& target) const {
  return stage + Resolved(target).substr(dir_.size());
}

void OutputSet::Commit(const std::vector<std::pair<std::string, std::string>>& files,
                       const Draw& draw) {
  std::vector<StreamedFile> streams;
  streams.reserve(files.size());
  for (const auto& f : files) {
    const std::string* contents = &f.second;
    streams.push_back({f.first, [contents](OutputSink& out) { out.Write(*contents); }});
  }
  Commit(streams, draw);
}

void OutputSet::Commit(const std::vector<StreamedFile>& files, const Draw& draw) {
  const auto in_family = [&](const fs::path& r) {
    return std::any_of(families_.begin(), families_.end(), [&](const Family& f) {
      const std::string n = r.filename().string();
      if (f.exact) return r.parent_path().string() == f.dir && n == f.prefix;
      return r.parent_path().string() == f.dir && n.rfind(f.prefix, 0) == 0 &&
             n.size() >= f.prefix.size() + f.suffix.size() &&
             n.compare(n.size() - f.suffix.size(), f.suffix.size(), f.suffix) == 0;
    });
  };
  for (const StreamedFile& f : files) {
    if (!Declared(f.path) && !in_family(Resolved(f.path))) {
      throw std::logic_error("OutputSet::Commit: '" + f.path + "' was not declared");
    }
  }
  const std::string stage = dir_ + "/" + kStagePrefix + std::to_string(::getpid());
  std::error_code ec;
  fs::remove_all(stage, ec);
  try {
    for (const StreamedFile& f : files) {
      const std::string s = StagedPath(stage, f.path);
      fs::create_directories(fs::path(s).parent_path(), ec);
      if (ec) throw WriteError("cannot write '" + f.path + "': " + ec.message());
      StageStream(s, f.path, f.produce);
    }
    if (draw) draw([&](const std::string& target) { return StagedPath(stage, target); });
    // Everything staged (tables and the figures drawn beside them) goes into place.
    std::vector<std::pair<fs::path, fs::path>> moves;
    std::set<std::string> written;
    for (fs::recursive_directory_iterator it(stage, ec), end; !ec && it != end; it.increment(ec)) {
      if (!it->is_regular_file(ec)) continue;
      const std::string rel = it->path().string().substr(stage.size());
      if (rel.find(".tmp.") != std::string::npos) continue;  // a drawer's unfinished file
      moves.emplace_back(it->path(), dir_ + rel);
      written.insert(dir_ + rel);
    }
    if (ec) throw WriteError("cannot write '" + name_ + "': " + ec.message());
    for (const auto& m : moves) {
      fs::create_directories(m.second.parent_path(), ec);
      if (ec || ::rename(m.first.c_str(), m.second.c_str()) != 0) {
        throw WriteError("cannot write '" + m.second.string() +
                         "': " + (ec ? ec.message() : std::strerror(errno)));
      }
    }
    for (const Family& fam : families_) {  // an earlier result's members not in this one
      for (fs::directory_iterator it(fam.dir, ec), end; !ec && it != end; it.increment(ec)) {
        if (in_family(it->path()) && written.count(it->path().string()) == 0) {
          fs::remove(it->path(), ec);
        }
      }
    }
  } catch (...) {
    fs::remove_all(stage, ec);
    throw;
  }
  fs::remove_all(stage, ec);
  keep_ = true;
}

}  // namespace smclab::core
