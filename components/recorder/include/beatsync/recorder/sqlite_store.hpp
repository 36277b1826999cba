// A recording: one SQLite file per run, one table per topic, one row per sample. Type-agnostic:
// a table is a list of typed columns; rows are vectors of values. Writes happen on a thread of
// their own, batched in transactions, so the DDS callbacks that enqueue rows never wait on disk.
#pragma once

#include <sqlite3.h>

#include <atomic>
#include <condition_variable>
#include <semaphore>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <variant>
#include <vector>

#include "beatsync/common/error.hpp"
#include "beatsync/common/pi_mutex.hpp"

namespace beatsync::recorder {

enum class ColumnType { kInteger, kReal, kText, kBlob };
// What a kBlob column holds: bytes, or a sequence of little-endian numbers.
enum class BlobElement { kBytes, kFloat32, kFloat64 };

struct Column {
  std::string name;
  ColumnType type;
  BlobElement element = BlobElement::kBytes;  // kBlob only: how its bytes read as values
};

using Blob = std::vector<std::uint8_t>;
using Value = std::variant<std::int64_t, double, std::string, Blob>;
// A query's value as a number or text (NULL and other types: 0 or empty).
std::int64_t AsInt(const Value& v);
double AsDouble(const Value& v);
std::string AsText(const Value& v);

struct Row {
  int table = 0;
  std::vector<Value> values;
};

class SqliteStore {
 public:
  // Creates (or truncates) the file. Throws InputError naming the path if it cannot.
  explicit SqliteStore(const std::string& path);
  ~SqliteStore();  // flushes everything queued, then closes
  SqliteStore(const SqliteStore&) = delete;
  SqliteStore& operator=(const SqliteStore&) = delete;

  // Declares a table (before the first Enqueue to it); returns its id.
  int AddTable(const std::string& name, const std::vector<Column>& columns);
  // Thread-safe, never blocks on disk.
  void Enqueue(Row row);
  // Waits until everything queued so far is on disk.
  void Flush();
  std::uint64_t rows_written() const { return written_.load(); }
  // Rows SQLite refused (disk full, ...), and its last message; the rest are still written.
  std::uint64_t rows_failed() const { return failed_.load(); }
  std::string last_error() const {
    std::lock_guard<std::mutex> lock(error_mutex_);
    return last_error_;
  }
  const std::string& path() const { return path_; }

 private:
  void WriterLoop();
  void WriteBatch(std::deque<Row>& batch);

  std::string path_;
  sqlite3* db_ = nullptr;
  std::vector<sqlite3_stmt*> inserts_;
  std::vector<std::size_t> widths_;
  // Shared by the real-time DDS callbacks and the normal-priority writer: priority inheritance.
  PiMutex mutex_;
  static constexpr std::size_t kBatchRows = 2000;  // a queue this long wakes the writer early
  std::counting_semaphore<1 << 20> wake_{0};       // wakes the writer (full batch, flush, stop)
  std::condition_variable_any done_cv_;            // the writer committed (Flush waits on it)
  std::deque<Row> queue_;
  bool stop_ = false;
  std::uint64_t enqueued_ = 0, committed_ = 0;
  std::atomic<std::uint64_t> written_{0}, failed_{0};
  mutable std::mutex error_mutex_;
  std::string last_error_;
  std::thread writer_;
};

// One query's rows, one at a time (replay streams a recording without loading it).
class SqliteCursor {
 public:
  SqliteCursor(sqlite3* db, const std::string& sql, const std::string& path);
  ~SqliteCursor();
  SqliteCursor(const SqliteCursor&) = delete;
  SqliteCursor& operator=(const SqliteCursor&) = delete;
  // The next row into *row; false at the end.
  // Throws InputError naming the file if SQLite fails mid-query (a corrupt recording).
  bool Next(std::vector<Value>* row);

 private:
  sqlite3* db_;
  std::string path_;
  sqlite3_stmt* st_ = nullptr;
};

// Reading a recording back (the report, replay, sysid).
class SqliteReader {
 public:
  explicit SqliteReader(const std::string& path);
  ~SqliteReader();
  bool HasTable(const std::string& name) const;
  // Whether `table` has `column` (a recording from an older version may lack a newer one).
  bool HasColumn(const std::string& table, const std::string& column) const;
  // Runs a query; the callback gets each row's values (integers, reals, text, blobs).
  void Query(const std::string& sql, const std::function<void(const std::vector<Value>&)>& row) const;
  std::unique_ptr<SqliteCursor> Open(const std::string& sql) const { return std::make_unique<SqliteCursor>(db_, sql, path_); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  sqlite3* db_ = nullptr;
};

}  // namespace beatsync::recorder
