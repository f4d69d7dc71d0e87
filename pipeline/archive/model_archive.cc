// The model archive's SQLite index and stored copies (see model_archive.h).
#include "archive/model_archive.h"

#include <sqlite3.h>

#include <filesystem>
#include <fstream>
#include <optional>

#include "core/error.h"
#include "core/sha256.h"
#include "io/artifact_atomic.h"

namespace aeroid {
namespace {

namespace fs = std::filesystem;

constexpr const char* kSchema = "aeroid.model_archive";
constexpr int kSchemaVersion = 1;

constexpr const char* kCreate = R"sql(
CREATE TABLE IF NOT EXISTS meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS versions(
  id TEXT PRIMARY KEY, parent TEXT NOT NULL, aircraft TEXT NOT NULL,
  structure_name TEXT NOT NULL, created_utc TEXT NOT NULL, source_path TEXT NOT NULL,
  tool_version TEXT NOT NULL, stage TEXT NOT NULL, options_sha256 TEXT NOT NULL,
  structure_sha256 TEXT NOT NULL, parameters INTEGER NOT NULL, estimates INTEGER NOT NULL,
  summary TEXT NOT NULL, metrics_source TEXT NOT NULL DEFAULT '',
  seq INTEGER NOT NULL);
CREATE TABLE IF NOT EXISTS inputs(version TEXT NOT NULL, position INTEGER NOT NULL,
  role TEXT NOT NULL, path TEXT NOT NULL, sha256 TEXT NOT NULL,
  PRIMARY KEY(version, position));
CREATE TABLE IF NOT EXISTS envelope(version TEXT NOT NULL, variable TEXT NOT NULL,
  min REAL NOT NULL, max REAL NOT NULL, source TEXT NOT NULL, PRIMARY KEY(version, variable));
CREATE TABLE IF NOT EXISTS metrics(version TEXT NOT NULL, name TEXT NOT NULL,
  value REAL NOT NULL, PRIMARY KEY(version, name));
CREATE TABLE IF NOT EXISTS tags(version TEXT NOT NULL, tag TEXT NOT NULL,
  PRIMARY KEY(version, tag));
)sql";

class Statement {
 public:
  Statement(sqlite3* db, const char* sql, const std::string& where) : db_(db), where_(where) {
    if (sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr) != SQLITE_OK) Fail("prepare");
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& Bind(int i, const std::string& v) {
    sqlite3_bind_text(stmt_, i, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
    return *this;
  }
  Statement& Bind(int i, double v) {
    sqlite3_bind_double(stmt_, i, v);
    return *this;
  }
  Statement& Bind(int i, int v) {
    sqlite3_bind_int64(stmt_, i, v);
    return *this;
  }
  // True while there is a row.
  bool Step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    Fail("step");
    return false;
  }
  void Run() {
    while (Step()) {
    }
    sqlite3_reset(stmt_);
  }
  std::string Text(int c) const {
    const unsigned char* t = sqlite3_column_text(stmt_, c);
    return t ? reinterpret_cast<const char*>(t) : "";
  }
  double Double(int c) const { return sqlite3_column_double(stmt_, c); }
  int Int(int c) const { return static_cast<int>(sqlite3_column_int64(stmt_, c)); }

 private:
  [[noreturn]] void Fail(const char* what) {
    throw InputError(where_, std::string("SQLite ") + what + " failed: " + sqlite3_errmsg(db_),
                     "Check that the archive's index.sqlite is a model archive and writable");
  }
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
  std::string where_;
};

void Exec(sqlite3* db, const char* sql, const std::string& where) {
  char* message = nullptr;
  if (sqlite3_exec(db, sql, nullptr, nullptr, &message) != SQLITE_OK) {
    const std::string m = message ? message : sqlite3_errmsg(db);
    sqlite3_free(message);
    throw InputError(where, "SQLite: " + m,
                     "Check that the archive's index.sqlite is a model archive and writable; "
                     "another process may hold it longer than the busy timeout");
  }
}

// BEGIN IMMEDIATE ... COMMIT, rolled back if the scope is left by an exception.
class Transaction {
 public:
  Transaction(sqlite3* db, const std::string& where) : db_(db), where_(where) {
    Exec(db_, "BEGIN IMMEDIATE", where_);
  }
  ~Transaction() {
    if (!done_) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
  }
  void Commit() {
    Exec(db_, "COMMIT", where_);
    done_ = true;
  }

 private:
  sqlite3* db_;
  std::string where_;
  bool done_ = false;
};

}  // namespace

struct ModelArchive::State {
  std::string folder, index;
  sqlite3* db = nullptr;
  ~State() { sqlite3_close(db); }
};

ModelArchive::ModelArchive(std::unique_ptr<State> state) : state_(std::move(state)) {}
ModelArchive::ModelArchive(ModelArchive&&) noexcept = default;
ModelArchive& ModelArchive::operator=(ModelArchive&&) noexcept = default;
ModelArchive::~ModelArchive() = default;

ModelArchive ModelArchive::Open(const std::string& folder, bool create) {
  auto s = std::make_unique<State>();
  s->folder = folder;
  s->index = (fs::path(folder) / "index.sqlite").string();
  std::error_code ec;
  if (create) {
    fs::create_directories(fs::path(folder) / "models", ec);
    if (ec)
      throw InputError(folder, "cannot create the model archive folder: " + ec.message(),
                       "Give a writable folder (--archive), or --no-archive");
  } else if (!fs::exists(s->index)) {
    throw InputError(folder, "is no model archive (no index.sqlite)",
                     "Give the archive folder with --archive (aeroid-estimate makes one beside "
                     "its --output), or register a model first: aeroid models register MODEL.h5");
  }
  const int flags = SQLITE_OPEN_READWRITE | (create ? SQLITE_OPEN_CREATE : 0);
  if (sqlite3_open_v2(s->index.c_str(), &s->db, flags, nullptr) != SQLITE_OK)
    throw InputError(s->index,
                     std::string("cannot open the archive index: ") +
                         (s->db ? sqlite3_errmsg(s->db) : "out of memory"),
                     "Check the folder's permissions");
  sqlite3_busy_timeout(s->db, kArchiveBusyTimeoutMs);
  Exec(s->db, "PRAGMA foreign_keys = ON", s->index);
  // Reading needs no write lock (an archive on a read-only share lists);
  // making one takes it, so two first registrations do not race.
  std::optional<Transaction> t;
  if (create) {
    t.emplace(s->db, s->index);
    Exec(s->db, kCreate, s->index);
  }
  std::string schema, version;
  {
    Statement get(s->db, "SELECT key, value FROM meta", s->index);
    while (get.Step()) (get.Text(0) == "schema" ? schema : version) = get.Text(1);
  }
  if (schema.empty() && create) {
    Statement put(s->db, "INSERT INTO meta(key, value) VALUES (?, ?)", s->index);
    put.Bind(1, std::string("schema")).Bind(2, std::string(kSchema)).Run();
    put.Bind(1, std::string("schema_version")).Bind(2, std::to_string(kSchemaVersion)).Run();
    schema = kSchema;
    version = std::to_string(kSchemaVersion);
  }
  if (schema != kSchema)
    throw InputError(s->index, "is an SQLite file but not a model archive index",
                     "Give the folder aeroid made (its index.sqlite)");
  if (version != std::to_string(kSchemaVersion))
    throw InputError(s->index,
                     "has archive schema version '" + version + "', this aeroid reads " +
                         std::to_string(kSchemaVersion),
                     "Use the aeroid that made it, or a new archive folder");
  if (t) t->Commit();
  return ModelArchive(std::move(s));
}

const std::string& ModelArchive::folder() const { return state_->folder; }

std::string ModelArchive::ModelPath(const std::string& id) const {
  return (fs::path(state_->folder) / "models" / (id + ".h5")).string();
}

bool ModelArchive::Register(const ModelVersion& v, const std::string& artifact_bytes) {
  AEROID_CHECK_MSG(Sha256Hex(artifact_bytes) == v.id, "a version's id is its artifact's SHA-256");
  sqlite3* db = state_->db;
  const std::string& where = state_->index;
  Transaction t(db, where);
  {
    Statement exists(db, "SELECT 1 FROM versions WHERE id = ?", where);
    if (exists.Bind(1, v.id).Step()) return false;
  }
  // The copy first (atomically, under the write lock): an index row always
  // has its file.
  const std::string path = ModelPath(v.id);
  const std::string temp = TemporaryPathFor(path);
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    out.write(artifact_bytes.data(), static_cast<std::streamsize>(artifact_bytes.size()));
    out.close();
    if (!out) {
      std::error_code ec;
      fs::remove(temp, ec);
      throw InputError(path, "cannot store the model in the archive",
                       "Check the archive folder's free space and permissions");
    }
  }
  PublishFile(temp, path);
  Statement seq(db, "SELECT COALESCE(MAX(seq), 0) + 1 FROM versions", where);
  seq.Step();
  const int next = seq.Int(0);
  Statement insert(db,
                   "INSERT INTO versions(id, parent, aircraft, structure_name, created_utc, "
                   "source_path, tool_version, stage, options_sha256, structure_sha256, "
                   "parameters, estimates, summary, seq) "
                   "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                   where);
  insert.Bind(1, v.id).Bind(2, v.parent).Bind(3, v.aircraft).Bind(4, v.structure_name);
  insert.Bind(5, v.created_utc).Bind(6, v.source_path).Bind(7, v.tool_version).Bind(8, v.stage);
  insert.Bind(9, v.options_sha256).Bind(10, v.structure_sha256).Bind(11, v.parameters);
  insert.Bind(12, v.estimates).Bind(13, v.summary).Bind(14, next).Run();
  Statement input(db, "INSERT INTO inputs VALUES (?, ?, ?, ?, ?)", where);
  for (size_t i = 0; i < v.inputs.size(); ++i)
    input.Bind(1, v.id)
        .Bind(2, static_cast<int>(i))
        .Bind(3, v.inputs[i].role)
        .Bind(4, v.inputs[i].path)
        .Bind(5, v.inputs[i].sha256)
        .Run();
  Statement range(db, "INSERT INTO envelope VALUES (?, ?, ?, ?, ?)", where);
  for (const EnvelopeRange& r : v.envelope)
    range.Bind(1, v.id).Bind(2, r.variable).Bind(3, r.min).Bind(4, r.max).Bind(5, r.source).Run();
  Statement tag(db, "INSERT OR IGNORE INTO tags VALUES (?, ?)", where);
  for (const std::string& name : v.tags) tag.Bind(1, v.id).Bind(2, name).Run();
  t.Commit();
  if (!v.metrics.empty()) SetMetrics(v.id, v.metrics, v.metrics_source);
  return true;
}

namespace {

ModelVersion ReadVersion(sqlite3* db, const Statement& row, const std::string& where) {
  ModelVersion v;
  v.id = row.Text(0);
  v.parent = row.Text(1);
  v.aircraft = row.Text(2);
  v.structure_name = row.Text(3);
  v.created_utc = row.Text(4);
  v.source_path = row.Text(5);
  v.tool_version = row.Text(6);
  v.stage = row.Text(7);
  v.options_sha256 = row.Text(8);
  v.structure_sha256 = row.Text(9);
  v.parameters = row.Int(10);
  v.estimates = row.Int(11);
  v.summary = row.Text(12);
  v.metrics_source = row.Text(13);
  Statement in(db, "SELECT role, path, sha256 FROM inputs WHERE version = ? ORDER BY position",
               where);
  in.Bind(1, v.id);
  while (in.Step()) v.inputs.push_back({in.Text(0), in.Text(1), in.Text(2)});
  Statement env(db,
                "SELECT variable, min, max, source FROM envelope WHERE version = ? "
                "ORDER BY variable",
                where);
  env.Bind(1, v.id);
  while (env.Step()) v.envelope.push_back({env.Text(0), env.Double(1), env.Double(2), env.Text(3)});
  Statement m(db, "SELECT name, value FROM metrics WHERE version = ? ORDER BY name", where);
  m.Bind(1, v.id);
  while (m.Step()) v.metrics.push_back({m.Text(0), m.Double(1)});
  Statement tags(db, "SELECT tag FROM tags WHERE version = ? ORDER BY tag", where);
  tags.Bind(1, v.id);
  while (tags.Step()) v.tags.push_back(tags.Text(0));
  return v;
}

constexpr const char* kColumns =
    "SELECT id, parent, aircraft, structure_name, created_utc, source_path, tool_version, stage, "
    "options_sha256, structure_sha256, parameters, estimates, summary, metrics_source "
    "FROM versions ";

}  // namespace

std::vector<ModelVersion> ModelArchive::List(const VersionFilter& filter) const {
  const std::string sql = std::string(kColumns) +
                          "WHERE (?1 = '' OR aircraft = ?1) AND (?2 = '' OR id IN "
                          "(SELECT version FROM tags WHERE tag = ?2)) ORDER BY seq";
  Statement s(state_->db, sql.c_str(), state_->index);
  s.Bind(1, filter.aircraft).Bind(2, filter.tag);
  std::vector<ModelVersion> out;
  while (s.Step()) out.push_back(ReadVersion(state_->db, s, state_->index));
  return out;
}

std::optional<ModelVersion> ModelArchive::Find(const std::string& id) const {
  const std::string sql = std::string(kColumns) + "WHERE id = ?";
  Statement s(state_->db, sql.c_str(), state_->index);
  s.Bind(1, id);
  if (!s.Step()) return std::nullopt;
  return ReadVersion(state_->db, s, state_->index);
}

ModelVersion ModelArchive::Get(const std::string& key) const {
  std::vector<std::string> ids;
  {
    Statement tag(state_->db, "SELECT version FROM tags WHERE tag = ?", state_->index);
    tag.Bind(1, key);
    while (tag.Step()) ids.push_back(tag.Text(0));
  }
  const bool hex =
      key.size() >= 4 && key.find_first_not_of("0123456789abcdef") == std::string::npos;
  if (ids.empty() && hex) {
    Statement s(state_->db, "SELECT id FROM versions WHERE substr(id, 1, ?) = ?", state_->index);
    s.Bind(1, static_cast<int>(key.size())).Bind(2, key);
    while (s.Step()) ids.push_back(s.Text(0));
  }
  if (ids.empty())
    throw InputError(state_->folder, "has no model version '" + key + "'",
                     "Give an id (at least its first 4 hex digits) or a tag; "
                     "aeroid models list shows them");
  if (ids.size() > 1)
    throw InputError(state_->folder,
                     "'" + key + "' matches " + std::to_string(ids.size()) + " versions",
                     "Give more digits of the id (aeroid models list)");
  return *Find(ids[0]);
}

std::optional<std::string> ModelArchive::FindByStructure(const std::string& sha) const {
  Statement s(state_->db,
              "SELECT id FROM versions WHERE structure_sha256 = ? ORDER BY seq DESC LIMIT 1",
              state_->index);
  s.Bind(1, sha);
  if (!s.Step()) return std::nullopt;
  return s.Text(0);
}

bool IsValidTag(const std::string& tag, std::string* why) {
  if (!tag.empty() && tag.find_first_of(" \t\n") == std::string::npos &&
      !(tag.size() >= 4 && tag.find_first_not_of("0123456789abcdef") == std::string::npos))
    return true;
  if (why)
    *why = "tag '" + tag +
           "' is empty, has blanks or looks like an id (name tags like flight-release-1 or "
           "baseline_2026)";
  return false;
}

void ModelArchive::Tag(const std::string& id, const std::string& tag) {
  if (!IsValidTag(tag, nullptr))
    throw InputError(state_->folder, "tag '" + tag + "' is empty, has blanks or looks like an id",
                     "Name tags like flight-release-1 or baseline_2026");
  Transaction t(state_->db, state_->index);
  Statement s(state_->db, "INSERT OR IGNORE INTO tags VALUES (?, ?)", state_->index);
  s.Bind(1, id).Bind(2, tag).Run();
  t.Commit();
}

void ModelArchive::SetMetrics(const std::string& id, const std::vector<VersionMetric>& metrics,
                              const std::string& source_sha256) {
  Transaction t(state_->db, state_->index);
  Statement clear(state_->db, "DELETE FROM metrics WHERE version = ?", state_->index);
  clear.Bind(1, id).Run();
  Statement put(state_->db, "INSERT OR REPLACE INTO metrics VALUES (?, ?, ?)", state_->index);
  for (const VersionMetric& m : metrics) put.Bind(1, id).Bind(2, m.name).Bind(3, m.value).Run();
  Statement src(state_->db, "UPDATE versions SET metrics_source = ? WHERE id = ?", state_->index);
  src.Bind(1, source_sha256).Bind(2, id).Run();
  t.Commit();
}

}  // namespace aeroid
