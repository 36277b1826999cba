#include "beatsync/recorder/sqlite_store.hpp"

#include <chrono>

#include "beatsync/common/node.hpp"

namespace beatsync::recorder {

std::int64_t AsInt(const Value& v) {
  if (const auto* i = std::get_if<std::int64_t>(&v)) return *i;
  if (const auto* d = std::get_if<double>(&v)) return static_cast<std::int64_t>(*d);
  return 0;
}
double AsDouble(const Value& v) {
  if (const auto* d = std::get_if<double>(&v)) return *d;
  if (const auto* i = std::get_if<std::int64_t>(&v)) return static_cast<double>(*i);
  return 0;
}
std::string AsText(const Value& v) {
  if (const auto* s = std::get_if<std::string>(&v)) return *s;
  return {};
}


namespace {
void Exec(sqlite3* db, const std::string& sql, const std::string& path) {
  char* err = nullptr;
  if (sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err ? err : "unknown";
    sqlite3_free(err);
    throw InputError(path + ": SQLite: " + msg + " (in: " + sql.substr(0, 80) + ")");
  }
}
const char* TypeName(ColumnType t) {
  switch (t) {
    case ColumnType::kInteger: return "INTEGER";
    case ColumnType::kReal: return "REAL";
    case ColumnType::kText: return "TEXT";
    case ColumnType::kBlob: return "BLOB";
  }
  return "BLOB";
}
std::string Quote(const std::string& name) { return "\"" + name + "\""; }
}  // namespace

SqliteStore::SqliteStore(const std::string& path) : path_(path) {
  for (const char* suffix : {"", "-wal", "-shm"}) std::remove((path + suffix).c_str());
  if (sqlite3_open(path.c_str(), &db_) != SQLITE_OK) {
    const std::string msg = db_ ? sqlite3_errmsg(db_) : "cannot open";
    sqlite3_close(db_);
    db_ = nullptr;
    throw InputError(path + ": cannot create the recording: " + msg);
  }
  // Durable enough for a recording, fast enough for thousands of rows a second.
  Exec(db_, "PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL;", path_);
  writer_ = std::thread([this] { WriterLoop(); });
}

SqliteStore::~SqliteStore() {
  {
    std::lock_guard<PiMutex> lock(mutex_);
    stop_ = true;
  }
  wake_.release();
  if (writer_.joinable()) writer_.join();
  for (sqlite3_stmt* s : inserts_) sqlite3_finalize(s);
  if (db_) {
    sqlite3_exec(db_, "PRAGMA wal_checkpoint(TRUNCATE);", nullptr, nullptr, nullptr);
    sqlite3_close(db_);
  }
}

int SqliteStore::AddTable(const std::string& name, const std::vector<Column>& columns) {
  std::lock_guard<PiMutex> lock(mutex_);
  std::string create = "CREATE TABLE IF NOT EXISTS " + Quote(name) + " (";
  std::string insert = "INSERT INTO " + Quote(name) + " VALUES (";
  for (std::size_t i = 0; i < columns.size(); ++i) {
    create += (i ? ", " : "") + Quote(columns[i].name) + " " + TypeName(columns[i].type);
    insert += i ? ", ?" : "?";
  }
  Exec(db_, create + ")", path_);
  sqlite3_stmt* st = nullptr;
  if (sqlite3_prepare_v2(db_, (insert + ")").c_str(), -1, &st, nullptr) != SQLITE_OK)
    throw InputError(path_ + ": SQLite: " + sqlite3_errmsg(db_));
  inserts_.push_back(st);
  widths_.push_back(columns.size());
  return static_cast<int>(inserts_.size()) - 1;
}

void SqliteStore::Enqueue(Row row) {
  bool full = false;
  {
    std::lock_guard<PiMutex> lock(mutex_);
    queue_.push_back(std::move(row));
    ++enqueued_;
    full = queue_.size() == kBatchRows;
  }
  // The writer wakes every 100 ms by itself; only a full batch wakes it early. A semaphore, not
  // a condition variable: condition_variable_any's own mutex has no priority inheritance, and a
  // real-time reader would wait on it behind the normal-priority writer.
  if (full) wake_.release();
}

void SqliteStore::Flush() {
  std::unique_lock<PiMutex> lock(mutex_);
  const std::uint64_t target = enqueued_;
  lock.unlock();
  wake_.release();
  lock.lock();
  done_cv_.wait(lock, [&] { return committed_ >= target; });
}

void SqliteStore::WriterLoop() {
  UseNormalScheduling();  // disk work never competes with a real-time node's loop
  std::deque<Row> batch;
  while (true) {
    {
      // Batch for up to 100 ms: one transaction per batch.
      (void)wake_.try_acquire_for(std::chrono::milliseconds(100));
      std::unique_lock<PiMutex> lock(mutex_);
      batch.swap(queue_);
      if (batch.empty() && stop_) break;
    }
    WriteBatch(batch);
    {
      std::lock_guard<PiMutex> lock(mutex_);
      committed_ += batch.size();
    }
    batch.clear();
    done_cv_.notify_all();
  }
}

void SqliteStore::WriteBatch(std::deque<Row>& batch) {
  if (batch.empty()) return;
  sqlite3_exec(db_, "BEGIN", nullptr, nullptr, nullptr);
  for (const Row& row : batch) {
    sqlite3_stmt* st = inserts_[static_cast<std::size_t>(row.table)];
    sqlite3_reset(st);
    for (std::size_t i = 0; i < row.values.size() && i < widths_[static_cast<std::size_t>(row.table)]; ++i) {
      const int c = static_cast<int>(i) + 1;
      std::visit(
          [&](const auto& v) {
            using T = std::decay_t<decltype(v)>;
            if constexpr (std::is_same_v<T, std::int64_t>) sqlite3_bind_int64(st, c, v);
            else if constexpr (std::is_same_v<T, double>) sqlite3_bind_double(st, c, v);
            else if constexpr (std::is_same_v<T, std::string>) sqlite3_bind_text(st, c, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
            else sqlite3_bind_blob(st, c, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
          },
          row.values[i]);
    }
    if (sqlite3_step(st) == SQLITE_DONE) {
      ++written_;
    } else {
      ++failed_;
      std::lock_guard<std::mutex> lock(error_mutex_);
      last_error_ = sqlite3_errmsg(db_);
    }
  }
  if (sqlite3_exec(db_, "COMMIT", nullptr, nullptr, nullptr) != SQLITE_OK) {
    std::lock_guard<std::mutex> lock(error_mutex_);
    last_error_ = std::string("COMMIT: ") + sqlite3_errmsg(db_);
  }
}

SqliteReader::SqliteReader(const std::string& path) : path_(path) {
  if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    const std::string msg = db_ ? sqlite3_errmsg(db_) : "cannot open";
    sqlite3_close(db_);
    db_ = nullptr;
    throw InputError(path + ": not a readable recording: " + msg);
  }
}

SqliteReader::~SqliteReader() {
  if (db_) sqlite3_close(db_);
}

bool SqliteReader::HasTable(const std::string& name) const {
  bool found = false;
  Query("SELECT name FROM sqlite_master WHERE type='table' AND name='" + name + "'",
        [&](const std::vector<Value>&) { found = true; });
  return found;
}

bool SqliteReader::HasColumn(const std::string& table, const std::string& column) const {
  bool found = false;
  Query("SELECT name FROM pragma_table_info('" + table + "')",
        [&](const std::vector<Value>& v) { found = found || AsText(v[0]) == column; });
  return found;
}

namespace {
void ReadRow(sqlite3_stmt* st, std::vector<Value>* values) {
  const int n = sqlite3_column_count(st);
  values->resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    Value& v = (*values)[static_cast<std::size_t>(i)];
    switch (sqlite3_column_type(st, i)) {
      case SQLITE_INTEGER: v = static_cast<std::int64_t>(sqlite3_column_int64(st, i)); break;
      case SQLITE_FLOAT: v = sqlite3_column_double(st, i); break;
      case SQLITE_TEXT: v = std::string(reinterpret_cast<const char*>(sqlite3_column_text(st, i))); break;
      case SQLITE_BLOB: {
        const auto* p = static_cast<const std::uint8_t*>(sqlite3_column_blob(st, i));
        v = Blob(p, p + sqlite3_column_bytes(st, i));
        break;
      }
      default: v = std::int64_t{0};
    }
  }
}
}  // namespace

void SqliteReader::Query(const std::string& sql, const std::function<void(const std::vector<Value>&)>& row) const {
  SqliteCursor cursor(db_, sql, path_);
  std::vector<Value> values;
  while (cursor.Next(&values)) row(values);
}

SqliteCursor::SqliteCursor(sqlite3* db, const std::string& sql, const std::string& path) : db_(db), path_(path) {
  if (sqlite3_prepare_v2(db, sql.c_str(), -1, &st_, nullptr) != SQLITE_OK)
    throw InputError(path + ": SQLite: " + sqlite3_errmsg(db) + " (in: " + sql.substr(0, 100) + ")");
}

SqliteCursor::~SqliteCursor() { sqlite3_finalize(st_); }

bool SqliteCursor::Next(std::vector<Value>* row) {
  const int rc = sqlite3_step(st_);
  if (rc == SQLITE_DONE) return false;
  if (rc != SQLITE_ROW) throw InputError(path_ + ": SQLite: " + sqlite3_errmsg(db_));
  ReadRow(st_, row);
  return true;
}

}  // namespace beatsync::recorder
