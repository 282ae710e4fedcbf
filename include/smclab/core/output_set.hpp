#pragma once
// One way in, one way out (docs/reliability.md). Every file a command reads goes through
// ReadTextFile (atomic_file.hpp), which notes it as one of this run's inputs; every file a
// command writes is declared on an OutputSet before any work, checked (not a folder, not an
// input, not declared twice), and written by one Commit: staged in a folder beside the result,
// figures drawn from the staged tables, then renamed in together. A result that cannot be
// written completely is not written at all, and a stop while figures are drawn leaves the
// earlier result as it was.

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "smclab/core/atomic_file.hpp"

namespace smclab::core {

/// While one is alive, ReadTextFile notes every file it reads, and OutputSet::Declare refuses a
/// target that is one of them (and ReadTextFile a file that is a declared target) — resolved
/// paths, so a link or `./` does not hide it. A command opens one around all its work; scopes
/// nest (the outermost clears what was noted).
class RunFilesScope {
 public:
  RunFilesScope();
  ~RunFilesScope();
  RunFilesScope(const RunFilesScope&) = delete;
  RunFilesScope& operator=(const RunFilesScope&) = delete;
};

/// Called by ReadTextFile: notes `path` as read by this run; throws InputError naming `what`
/// when it is one of this run's declared outputs. Does nothing outside a RunFilesScope.
void NoteInputFile(const std::string& path, const std::string& what);

/// The files of one result, declared before any work and written together.
class OutputSet {
 public:
  /// Draws figures from the staged tables: `staged(target)` is where a declared target's
  /// staged copy is; files it writes beside them become part of the result.
  using Draw = std::function<void(const std::function<std::string(const std::string&)>& staged)>;

  OutputSet() = default;
  /// A result that is a folder: created when missing (and removed again, when it is still
  /// empty, unless Keep() is called), checked writable, locked for one writer (flock on the
  /// folder, no lock file).
  static OutputSet Folder(const std::string& dir);
  /// A result of sibling files in `dir` (a gains file with its history and checkpoint): `dir`
  /// created when missing as above; the lock is `lock_file` (removed when released).
  static OutputSet Beside(const std::string& dir, const std::string& lock_file,
                          const std::string& name);
  OutputSet(OutputSet&& other) noexcept;
  OutputSet& operator=(OutputSet&& other) noexcept;
  ~OutputSet();

  /// A target of the result, inside the output's folder. Throws InputError naming the target
  /// when it is a folder or anything but a regular file, one of this run's input files, or
  /// already declared; removes its stale temporaries (`<path>.tmp.*`, left by a
  /// killed writer: the lock says none is writing now).
  void Declare(const std::string& path);
  /// Files an earlier result may have left that this one replaces: `dir`'s files whose names
  /// start with `prefix` and end with `suffix` (a front's member_N.ini, figN.png). Commit
  /// removes those it does not write, so no member or figure outlives the result it was of.
  void DeclareFamily(const std::string& dir, const std::string& prefix, const std::string& suffix);
  /// A declared target that a Commit not writing it removes (a figure: with --no-plots no
  /// figure stays beside tables it was not drawn from).
  void DeclareReplaced(const std::string& path);

  /// Writes the result: every file (each declared, or in a declared family) is staged, `draw`
  /// runs on the staged copies, then every staged file is renamed into place and the family
  /// members not written are removed. Throws WriteError (nothing of the new result is in
  /// place, the earlier one untouched) or what `draw` throws (core::Interrupted for a stop).
  void Commit(const std::vector<StreamedFile>& files, const Draw& draw = {});
  void Commit(const std::vector<std::pair<std::string, std::string>>& files, const Draw& draw = {});

  /// The result stands (written, or an interrupted run's partial result): a folder this set
  /// created is kept.
  void Keep() { keep_ = true; }
  const std::string& name() const { return name_; }  ///< As given.

 private:
  struct Family {
    std::string dir, prefix, suffix;
    bool exact{false};  ///< prefix is the whole name
  };
  static OutputSet Open(const std::string& dir, const std::string& name,
                        const std::function<OutputLock()>& lock);
  bool Declared(const std::string& path) const;
  std::string StagedPath(const std::string& stage, const std::string& target) const;
  void Release();

  std::string dir_;          ///< The folder every target is in (or below).
  std::string name_;         ///< The output as the user named it, for messages.
  std::string created_dir_;  ///< The folder as given, removed again when we created it.
  bool created_{false}, keep_{false};
  OutputLock lock_;
  std::vector<std::string> targets_;  ///< Resolved.
  std::vector<Family> families_;
};

}  // namespace smclab::core
