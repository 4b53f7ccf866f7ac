// MuJoCo models and data owned with RAII, loaded from an MJCF file or from generated XML, and the
// error handling every motiongen call into MuJoCo goes through (issue 15, "The MuJoCo bridge";
// the pre-grasp scenes of thesis ch. 5 are loaded through it). Needs the component
// motiongen::mujoco (Debian libmujoco-dev 2.2.2).
//
// Errors. MuJoCo reports a fatal error by calling mju_user_error and, if none is installed,
// prints, writes MUJOCO_LOG.TXT and exits the process. The handler installed here never lets it
// exit: every call motiongen makes runs inside a trap (detail::trap_errors) and the handler jumps
// back to it with std::longjmp, where the message becomes a motiongen::Error. It does not throw
// from the handler: a C++ exception unwinding through MuJoCo's C frames is undefined behaviour,
// which is why MuJoCo's own Python bindings do the same setjmp/longjmp round trip
// (google-deepmind/mujoco python/mujoco/errors.h: "We shouldn't throw a C++ exception from a
// function that's a callback from C"). Warnings are recorded per thread (last_warning()) instead
// of being printed and appended to MUJOCO_LOG.TXT in the working directory; the engine's own
// warning counters (mjData::warning) are what the environments check (environment.hpp).
// MuJoCo 2.2.2 has one global handler pair, not a per-thread one: a handler the user installed
// before the first motiongen call is kept and called for errors outside motiongen's calls.
//
// Loading. mj_loadXML reads a file or a virtual file system (mjVFS); 2.2.2 has no call that
// loads from a string, so generated XML goes through an mjVFS (about 2 MB: heap-allocated here,
// never on the stack). MuJoCo's compiler swaps the global error handlers while it runs, so loads
// are serialized by a mutex; do not load a model while another thread steps one whose errors you
// need trapped (a rare case: an error during a step, such as a stack overflow).
#pragma once

#include <mujoco/mujoco.h>

#include <csetjmp>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <string_view>
#include <utility>

#include "motiongen/core/error.hpp"

namespace motiongen::sim::mujoco {

namespace detail {

struct ErrorTrap {
  std::jmp_buf env;
};

// Per-thread state of the handlers. Fixed-size buffers: recording a message never allocates.
struct HandlerState {
  ErrorTrap* trap = nullptr;  // the innermost trap_errors() on this thread, or null
  char error[1024] = {};
  char warning[1024] = {};
  std::uint64_t warnings = 0;
};

inline HandlerState& handler_state() {
  thread_local HandlerState state;
  return state;
}

// Handlers that were installed before motiongen's (kept and called outside motiongen's calls).
inline void (*previous_error_handler)(const char*) = nullptr;
inline void (*previous_warning_handler)(const char*) = nullptr;

inline void copy_message(char* buffer, std::size_t size, const char* message) noexcept {
  std::snprintf(buffer, size, "%s", message != nullptr ? message : "(no message)");
}

// Called by MuJoCo's C code: must not throw. Inside a trap it jumps back to it; outside any
// motiongen call there is nothing safe to return to (MuJoCo's callers assume the handler does not
// return), so a handler installed before motiongen's gets the message, and then the process ends
// as MuJoCo's default would have ended it.
inline void on_error(const char* message) noexcept {
  HandlerState& state = handler_state();
  copy_message(state.error, sizeof state.error, message);
  if (state.trap != nullptr) std::longjmp(state.trap->env, 1);
  if (previous_error_handler != nullptr) previous_error_handler(message);
  std::fprintf(stderr, "motiongen: MuJoCo error outside a motiongen call (cannot be recovered): %s\n", state.error);
  std::abort();
}

inline void on_warning(const char* message) noexcept {
  HandlerState& state = handler_state();
  copy_message(state.warning, sizeof state.warning, message);
  ++state.warnings;
  if (previous_warning_handler != nullptr) previous_warning_handler(message);
}

}  // namespace detail

/// Installs motiongen's MuJoCo error and warning handlers (once per process; every Model and Data
/// constructor calls it, so users never need to).
inline void install_error_handlers() {
  static const bool installed = [] {
    if (mju_user_error != &detail::on_error) {
      detail::previous_error_handler = mju_user_error;
      mju_user_error = &detail::on_error;
    }
    if (mju_user_warning != &detail::on_warning) {
      detail::previous_warning_handler = mju_user_warning;
      mju_user_warning = &detail::on_warning;
    }
    return true;
  }();
  static_cast<void>(installed);
}

/// The last MuJoCo warning on this thread ("" if none) and how many there were. The environments
/// read the engine's counters in mjData instead; these are for diagnostics.
inline const char* last_warning() { return detail::handler_state().warning; }
inline std::uint64_t warning_count() { return detail::handler_state().warnings; }

namespace detail {

/// Runs `call`, a lambda around MuJoCo calls; returns false, with MuJoCo's message in
/// handler_state().error, if MuJoCo raised an error inside it. The lambda must create no object
/// with a destructor (a longjmp skips destructors) and must not throw. Allocates nothing.
template <class Call>
[[nodiscard]] bool trap_errors(Call& call) noexcept {
  HandlerState& state = handler_state();
  ErrorTrap trap;
  ErrorTrap* const previous = state.trap;
  state.trap = &trap;
  if (setjmp(trap.env) != 0) {
    state.trap = previous;
    return false;
  }
  call();
  state.trap = previous;
  return true;
}

/// trap_errors, then a motiongen::Error "<context>: MuJoCo error: <message>" if MuJoCo failed.
template <class Call, class... Context>
void checked(Call&& call, const Context&... context) {
  if (!trap_errors(call)) fail(context..., ": MuJoCo error: ", handler_state().error);
}

inline std::mutex& load_mutex() {
  static std::mutex mutex;
  return mutex;
}

// MuJoCo's error buffer ends with a newline; a message reads better without it.
inline std::string trimmed(const char* text) {
  std::string s(text);
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

struct VfsDeleter {
  void operator()(mjVFS* vfs) const noexcept {
    mj_deleteVFS(vfs);
    delete vfs;
  }
};
using VfsPtr = std::unique_ptr<mjVFS, VfsDeleter>;

inline VfsPtr make_vfs() {
  auto* raw = new mjVFS;  // ~2 MB (2,024,008 bytes in 2.2.2): never on the stack
  mj_defaultVFS(raw);
  return VfsPtr(raw);
}

}  // namespace detail

/// A file of a model loaded from memory (a mesh, an included XML), by the name the MJCF uses.
struct Asset {
  std::string_view name;
  std::string_view contents;
};

class Data;

/// Owns one compiled mjModel (mj_deleteModel on destruction); move-only, `copy()` for an
/// independent copy (mj_copyModel). A model is read-only while any Data made from it steps, so
/// one const Model can serve many threads, each with its own Data (bitwise-reproducible rollouts,
/// rl-notes.md sec. 5.2).
class Model {
 public:
  /// Compiles an MJCF file. Errors (missing file, malformed XML, a compiler error) name the file
  /// and carry MuJoCo's message.
  static Model load_file(const std::string& path) {
    install_error_handlers();
    check(!path.empty(), "mujoco::Model::load_file: empty file name");
    std::error_code ec;
    check(std::filesystem::is_regular_file(path, ec), "mujoco::Model::load_file: MJCF file '", path,
          "' does not exist or is not a regular file");
    char error[1024] = "";
    mjModel* m = nullptr;
    {
      const std::lock_guard<std::mutex> lock(detail::load_mutex());
      auto call = [&] { m = mj_loadXML(path.c_str(), nullptr, error, sizeof error); };
      detail::checked(call, "mujoco::Model::load_file: MJCF file '", path, "'");
    }
    if (m == nullptr) fail("mujoco::Model::load_file: cannot load MJCF file '", path, "': ", detail::trimmed(error));
    return Model(m, "file '" + path + "'", detail::trimmed(error));
  }

  /// Compiles MJCF text (generated XML) through MuJoCo's virtual file system, with optional
  /// assets beside it. `name` is the file name the text gets in the VFS (MuJoCo keeps base names
  /// only, so neither it nor an asset name may contain a directory) and appears in messages.
  static Model load_xml(std::string_view xml, std::string_view name = "model.xml", std::span<const Asset> assets = {}) {
    install_error_handlers();
    check(!xml.empty(), "mujoco::Model::load_xml: the MJCF text '", name, "' is empty");
    detail::VfsPtr vfs = detail::make_vfs();
    add_to_vfs(*vfs, name, xml, name);
    for (const Asset& asset : assets) add_to_vfs(*vfs, asset.name, asset.contents, name);
    const std::string file(name);
    char error[1024] = "";
    mjModel* m = nullptr;
    {
      const std::lock_guard<std::mutex> lock(detail::load_mutex());
      mjVFS* v = vfs.get();
      auto call = [&] { m = mj_loadXML(file.c_str(), v, error, sizeof error); };
      detail::checked(call, "mujoco::Model::load_xml: generated MJCF '", file, "'");
    }
    if (m == nullptr)
      fail("mujoco::Model::load_xml: cannot load generated MJCF '", file, "' (", xml.size(), " bytes): ",
           detail::trimmed(error));
    return Model(m, "generated MJCF '" + file + "'", detail::trimmed(error));
  }

  Model(const Model&) = delete;
  Model& operator=(const Model&) = delete;
  Model(Model&& other) noexcept
      : m_(std::exchange(other.m_, nullptr)), source_(std::move(other.source_)), warning_(std::move(other.warning_)) {}
  Model& operator=(Model&& other) noexcept {
    if (this != &other) {
      if (m_ != nullptr) mj_deleteModel(m_);
      m_ = std::exchange(other.m_, nullptr);
      source_ = std::move(other.source_);
      warning_ = std::move(other.warning_);
    }
    return *this;
  }
  ~Model() {
    if (m_ != nullptr) mj_deleteModel(m_);
  }

  /// An independent copy (per-environment randomization of masses or friction needs one).
  [[nodiscard]] Model copy() const {
    valid();
    mjModel* m = nullptr;
    auto call = [&] { m = mj_copyModel(nullptr, m_); };
    detail::checked(call, "mujoco::Model::copy of ", source_);
    check(m != nullptr, "mujoco::Model::copy of ", source_, ": mj_copyModel failed");
    return Model(m, source_, warning_);
  }

  [[nodiscard]] const mjModel* get() const { return m_; }
  /// Mutable access for parameter edits between steps (never while a Data of it steps).
  [[nodiscard]] mjModel* get_mutable() { return m_; }
  /// Where the model came from ("file 'x.xml'" or "generated MJCF 'x.xml'"), for messages.
  [[nodiscard]] const std::string& source() const { return source_; }
  /// What MuJoCo's compiler wrote into its error buffer for a model it did compile ("" if
  /// nothing): a warning.
  [[nodiscard]] const std::string& load_warning() const { return warning_; }

  [[nodiscard]] int nq() const { return valid()->nq; }
  [[nodiscard]] int nv() const { return valid()->nv; }
  [[nodiscard]] int nu() const { return valid()->nu; }
  [[nodiscard]] int nbody() const { return valid()->nbody; }
  [[nodiscard]] int njnt() const { return valid()->njnt; }
  [[nodiscard]] int ngeom() const { return valid()->ngeom; }
  [[nodiscard]] int nsensor() const { return valid()->nsensor; }
  [[nodiscard]] int nsensordata() const { return valid()->nsensordata; }
  [[nodiscard]] double timestep() const { return valid()->opt.timestep; }

  /// Id of the object of `type` (mjOBJ_JOINT, ...) named `name`; an Error naming the model, the
  /// type and the names that do exist if there is none.
  [[nodiscard]] int id(mjtObj type, std::string_view name) const {
    valid();
    const std::string key(name);
    const int found = mj_name2id(m_, type, key.c_str());
    if (found >= 0) return found;
    const char* type_name = mju_type2Str(type);
    fail("mujoco::Model: ", source_, " has no ", type_name != nullptr ? type_name : "object", " named '", key,
         "' (", names(type), ")");
  }
  [[nodiscard]] int joint_id(std::string_view name) const { return id(mjOBJ_JOINT, name); }
  [[nodiscard]] int actuator_id(std::string_view name) const { return id(mjOBJ_ACTUATOR, name); }
  [[nodiscard]] int sensor_id(std::string_view name) const { return id(mjOBJ_SENSOR, name); }
  [[nodiscard]] int body_id(std::string_view name) const { return id(mjOBJ_BODY, name); }
  [[nodiscard]] int geom_id(std::string_view name) const { return id(mjOBJ_GEOM, name); }
  [[nodiscard]] int site_id(std::string_view name) const { return id(mjOBJ_SITE, name); }

  /// The names of every object of `type`, comma-separated ("none" if there is none).
  [[nodiscard]] std::string names(mjtObj type) const {
    valid();
    std::string out;
    const int n = count(type);
    for (int i = 0; i < n; ++i) {
      const char* nm = mj_id2name(m_, type, i);
      if (nm == nullptr || *nm == '\0') continue;
      if (!out.empty()) out += ", ";
      out += nm;
    }
    return out.empty() ? std::string("no named ones") : "named: " + out;
  }

 private:
  friend class Data;
  Model(mjModel* m, std::string source, std::string warning)
      : m_(m), source_(std::move(source)), warning_(std::move(warning)) {}

  const mjModel* valid() const {
    check(m_ != nullptr, "mujoco::Model: use of a moved-from model");
    return m_;
  }

  int count(mjtObj type) const {
    switch (type) {
      case mjOBJ_BODY: return m_->nbody;
      case mjOBJ_JOINT: return m_->njnt;
      case mjOBJ_GEOM: return m_->ngeom;
      case mjOBJ_SITE: return m_->nsite;
      case mjOBJ_ACTUATOR: return m_->nu;
      case mjOBJ_SENSOR: return m_->nsensor;
      case mjOBJ_MESH: return m_->nmesh;
      case mjOBJ_CAMERA: return m_->ncam;
      case mjOBJ_TENDON: return m_->ntendon;
      case mjOBJ_KEY: return m_->nkey;
      default: return 0;
    }
  }

  static void add_to_vfs(mjVFS& vfs, std::string_view file, std::string_view contents, std::string_view model) {
    check(!file.empty(), "mujoco::Model::load_xml('", model, "'): an asset has an empty name");
    check(file.find_first_of("/\\") == std::string_view::npos, "mujoco::Model::load_xml('", model, "'): file name '",
          file, "' contains a directory; MuJoCo's virtual file system keeps base names only");
    check(file.size() < static_cast<std::size_t>(mjMAXVFSNAME), "mujoco::Model::load_xml('", model,
          "'): file name '", file, "' is longer than MuJoCo's limit of ", mjMAXVFSNAME - 1, " characters");
    check(!contents.empty(), "mujoco::Model::load_xml('", model, "'): file '", file, "' is empty");
    check(contents.size() < static_cast<std::size_t>(std::numeric_limits<int>::max()), "mujoco::Model::load_xml('",
          model, "'): file '", file, "' has ", contents.size(), " bytes, more than MuJoCo's int sizes allow");
    const std::string key(file);
    int status = 0;
    mjVFS* v = &vfs;
    const int size = static_cast<int>(contents.size());
    auto make = [&] { status = mj_makeEmptyFileVFS(v, key.c_str(), size); };
    detail::checked(make, "mujoco::Model::load_xml('", model, "'): adding '", key, "' to the virtual file system");
    check(status != 1, "mujoco::Model::load_xml('", model, "'): the virtual file system is full (", mjMAXVFS,
          " files) at '", key, "'");
    check(status != 2, "mujoco::Model::load_xml('", model, "'): two files named '", key, "'");
    check(status == 0, "mujoco::Model::load_xml('", model, "'): mj_makeEmptyFileVFS('", key, "') returned ", status);
    const int index = mj_findFileVFS(v, key.c_str());
    check(index >= 0 && vfs.filedata[index] != nullptr, "mujoco::Model::load_xml('", model, "'): file '", key,
          "' not found in the virtual file system after adding it");
    std::memcpy(vfs.filedata[index], contents.data(), contents.size());
  }

  mjModel* m_ = nullptr;
  std::string source_;
  std::string warning_;
};

/// Owns one mjData (mj_deleteData on destruction); move-only. It must not outlive the Model it
/// was made from, and is used with that model only.
class Data {
 public:
  explicit Data(const Model& model) {
    install_error_handlers();
    const mjModel* m = model.valid();
    auto call = [&] { d_ = mj_makeData(m); };
    detail::checked(call, "mujoco::Data for ", model.source());
    check(d_ != nullptr, "mujoco::Data for ", model.source(), ": mj_makeData failed");
  }
  Data(const Data&) = delete;
  Data& operator=(const Data&) = delete;
  Data(Data&& other) noexcept : d_(std::exchange(other.d_, nullptr)) {}
  Data& operator=(Data&& other) noexcept {
    if (this != &other) {
      if (d_ != nullptr) mj_deleteData(d_);
      d_ = std::exchange(other.d_, nullptr);
    }
    return *this;
  }
  ~Data() {
    if (d_ != nullptr) mj_deleteData(d_);
  }

  [[nodiscard]] mjData* get() { return d_; }
  [[nodiscard]] const mjData* get() const { return d_; }

 private:
  mjData* d_ = nullptr;
};

}  // namespace motiongen::sim::mujoco
