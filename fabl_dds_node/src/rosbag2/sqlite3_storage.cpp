// rosbag2's sqlite3 storage (.db3): tables topics, messages (with timestamp_idx), schema, metadata and
// message_definitions, as rosbag2_storage_default_plugins creates them (schema version 4).

#include <sqlite3.h>

#include <map>
#include <set>

#include "storage.hpp"

namespace fabl_dds_node::rosbag2
{
namespace
{

class Database
{
public:
  Database(const std::filesystem::path & file, int flags)
  : file_(file.string())
  {
    if (sqlite3_open_v2(file_.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
      const std::string why = db_ ? sqlite3_errmsg(db_) : "out of memory";
      sqlite3_close(db_);
      throw BagError(file_ + ": cannot be opened as sqlite3: " + why);
    }
  }
  ~Database() {sqlite3_close(db_);}
  Database(const Database &) = delete;
  Database & operator=(const Database &) = delete;

  void exec(const std::string & sql)
  {
    char * error = nullptr;
    if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &error) != SQLITE_OK) {
      const std::string why = error ? error : sqlite3_errmsg(db_);
      sqlite3_free(error);
      throw BagError(file_ + ": " + why);
    }
  }
  sqlite3_stmt * prepare(const std::string & sql)
  {
    sqlite3_stmt * s = nullptr;
    if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &s, nullptr) != SQLITE_OK) {
      throw BagError(file_ + ": " + sqlite3_errmsg(db_) + " (not a rosbag2 sqlite3 file?)");
    }
    return s;
  }
  [[noreturn]] void fail(const std::string & what) const
  {
    throw BagError(file_ + ": " + what + ": " + sqlite3_errmsg(db_));
  }
  bool has_column(const std::string & table, const std::string & column)
  {
    Statement s(*this, "PRAGMA table_info(" + table + ")");
    while (sqlite3_step(s.get()) == SQLITE_ROW) {
      const auto * name = sqlite3_column_text(s.get(), 1);
      if (name && column == reinterpret_cast<const char *>(name)) {return true;}
    }
    return false;
  }

  class Statement
  {
  public:
    Statement(Database & db, const std::string & sql) : s_(db.prepare(sql)) {}
    ~Statement() {sqlite3_finalize(s_);}
    Statement(const Statement &) = delete;
    Statement & operator=(const Statement &) = delete;
    sqlite3_stmt * get() const {return s_;}
  private:
    sqlite3_stmt * s_;
  };

  const std::string & file() const {return file_;}

private:
  std::string file_;
  sqlite3 * db_{nullptr};
};

std::string text(sqlite3_stmt * s, int column)
{
  const auto * t = sqlite3_column_text(s, column);
  return t ? reinterpret_cast<const char *>(t) : "";
}

class Sqlite3Reader : public StorageReader
{
public:
  explicit Sqlite3Reader(const std::filesystem::path & file)
  : db_(file, SQLITE_OPEN_READONLY)
  {
    const bool qos = db_.has_column("topics", "offered_qos_profiles");
    const bool hash = db_.has_column("topics", "type_description_hash");
    Database::Statement t(db_, std::string("SELECT id, name, type, serialization_format") +
      (qos ? ", offered_qos_profiles" : ", ''") + (hash ? ", type_description_hash" : ", ''") + " FROM topics");
    int rc;
    while ((rc = sqlite3_step(t.get())) == SQLITE_ROW) {
      TopicInfo topic;
      topic.name = text(t.get(), 1);
      topic.type = text(t.get(), 2);
      topic.serialization_format = text(t.get(), 3);
      topic.offered_qos_profiles = text(t.get(), 4);
      topic.type_description_hash = text(t.get(), 5);
      names_[sqlite3_column_int64(t.get(), 0)] = topics_.size();
      topics_.push_back(std::move(topic));
    }
    if (rc != SQLITE_DONE) {db_.fail("reading the topics table");}
    if (db_.has_column("message_definitions", "encoded_message_definition")) {   // from schema version 4 on
      Database::Statement d(db_, "SELECT topic_type, encoding, encoded_message_definition FROM message_definitions");
      while ((rc = sqlite3_step(d.get())) == SQLITE_ROW) {
        if (text(d.get(), 1) != std::string("ros2msg")) {continue;}
        for (auto & topic : topics_) {
          if (topic.type == text(d.get(), 0)) {topic.message_definition = text(d.get(), 2);}
        }
      }
      if (rc != SQLITE_DONE) {db_.fail("reading the message_definitions table");}
    }
    Database::Statement c(db_, "SELECT topic_id, COUNT(*) FROM messages GROUP BY topic_id");
    while ((rc = sqlite3_step(c.get())) == SQLITE_ROW) {
      const auto it = names_.find(sqlite3_column_int64(c.get(), 0));
      if (it == names_.end()) {
        throw BagError(db_.file() + ": messages of topic_id " + std::to_string(sqlite3_column_int64(c.get(), 0)) +
                " that the topics table does not have");
      }
      topics_[it->second].message_count = static_cast<std::uint64_t>(sqlite3_column_int64(c.get(), 1));
    }
    if (rc != SQLITE_DONE) {db_.fail("counting the messages");}
    messages_ = std::make_unique<Database::Statement>(db_,
        "SELECT topic_id, timestamp, data FROM messages ORDER BY timestamp, id");
  }

  std::vector<TopicInfo> topics() const override {return topics_;}

  bool next(BagMessage & m) override
  {
    const int rc = sqlite3_step(messages_->get());
    if (rc == SQLITE_DONE) {return false;}
    if (rc != SQLITE_ROW) {db_.fail("reading the messages table");}
    auto * s = messages_->get();
    const auto it = names_.find(sqlite3_column_int64(s, 0));
    if (it == names_.end()) {
      throw BagError(db_.file() + ": a message of topic_id " + std::to_string(sqlite3_column_int64(s, 0)) +
              " that the topics table does not have");
    }
    m.topic = topics_[it->second].name;
    m.timestamp_ns = sqlite3_column_int64(s, 1);
    const auto * data = static_cast<const std::uint8_t *>(sqlite3_column_blob(s, 2));
    m.data.assign(data, data + sqlite3_column_bytes(s, 2));
    return true;
  }

private:
  Database db_;
  std::vector<TopicInfo> topics_;
  std::map<sqlite3_int64, std::size_t> names_;
  std::unique_ptr<Database::Statement> messages_;
};

class Sqlite3Writer : public StorageWriter
{
public:
  explicit Sqlite3Writer(const std::filesystem::path & file)
  : db_(file, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE)
  {
    // rosbag2's pragmas for recording: no rollback journal on disk, writes batched in one transaction.
    db_.exec("PRAGMA journal_mode=MEMORY; PRAGMA synchronous=NORMAL;");
    db_.exec(
      "CREATE TABLE schema(schema_version INTEGER PRIMARY KEY,ros_distro TEXT NOT NULL);"
      "INSERT INTO schema VALUES (4, 'jazzy');"
      "CREATE TABLE metadata(id INTEGER PRIMARY KEY,metadata_version INTEGER NOT NULL,metadata TEXT NOT NULL);"
      "CREATE TABLE topics(id INTEGER PRIMARY KEY,name TEXT NOT NULL,type TEXT NOT NULL,"
      "serialization_format TEXT NOT NULL,offered_qos_profiles TEXT NOT NULL,type_description_hash TEXT NOT NULL);"
      "CREATE TABLE message_definitions(id INTEGER PRIMARY KEY,topic_type TEXT NOT NULL,encoding TEXT NOT NULL,"
      "encoded_message_definition TEXT NOT NULL,type_description_hash TEXT NOT NULL);"
      "CREATE TABLE messages(id INTEGER PRIMARY KEY,topic_id INTEGER NOT NULL,timestamp INTEGER NOT NULL, data BLOB NOT NULL);"
      "CREATE INDEX timestamp_idx ON messages (timestamp ASC);"
      "BEGIN TRANSACTION;");
    insert_ = std::make_unique<Database::Statement>(db_,
        "INSERT INTO messages (topic_id, timestamp, data) VALUES (?, ?, ?)");
  }

  void add_topic(const TopicInfo & t) override
  {
    Database::Statement s(db_, "INSERT INTO topics (id, name, type, serialization_format, offered_qos_profiles, "
      "type_description_hash) VALUES (?, ?, ?, ?, ?, ?)");
    sqlite3_bind_int64(s.get(), 1, static_cast<sqlite3_int64>(++topics_));
    sqlite3_bind_text(s.get(), 2, t.name.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(s.get(), 3, t.type.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(s.get(), 4, t.serialization_format.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(s.get(), 5, t.offered_qos_profiles.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(s.get(), 6, t.type_description_hash.c_str(), -1, SQLITE_TRANSIENT);
    if (sqlite3_step(s.get()) != SQLITE_DONE) {db_.fail("adding topic " + t.name);}
    if (definitions_.insert(t.type).second) {
      Database::Statement d(db_, "INSERT INTO message_definitions (topic_type, encoding, encoded_message_definition, "
        "type_description_hash) VALUES (?, ?, ?, ?)");
      sqlite3_bind_text(d.get(), 1, t.type.c_str(), -1, SQLITE_TRANSIENT);
      sqlite3_bind_text(d.get(), 2, t.message_definition.empty() ? "unknown" : "ros2msg", -1, SQLITE_STATIC);
      sqlite3_bind_text(d.get(), 3, t.message_definition.c_str(), -1, SQLITE_TRANSIENT);
      sqlite3_bind_text(d.get(), 4, t.type_description_hash.c_str(), -1, SQLITE_TRANSIENT);
      if (sqlite3_step(d.get()) != SQLITE_DONE) {db_.fail("adding the definition of " + t.type);}
    }
  }

  void write(std::size_t topic_index, const BagMessage & m) override
  {
    auto * s = insert_->get();
    sqlite3_reset(s);
    sqlite3_bind_int64(s, 1, static_cast<sqlite3_int64>(topic_index + 1));
    sqlite3_bind_int64(s, 2, m.timestamp_ns);
    sqlite3_bind_blob(s, 3, m.data.data(), static_cast<int>(m.data.size()), SQLITE_STATIC);
    if (sqlite3_step(s) != SQLITE_DONE) {db_.fail("writing a message of " + m.topic);}
  }

  void close(const BagMetadata & metadata) override
  {
    insert_.reset();
    // rosbag2 keeps a copy of metadata.yaml in the file too.
    Database::Statement s(db_, "INSERT INTO metadata (metadata_version, metadata) VALUES (?, ?)");
    sqlite3_bind_int(s.get(), 1, metadata.version);
    const std::string yaml = metadata_yaml(metadata, false);
    sqlite3_bind_text(s.get(), 2, yaml.c_str(), -1, SQLITE_TRANSIENT);
    if (sqlite3_step(s.get()) != SQLITE_DONE) {db_.fail("writing the metadata table");}
    db_.exec("COMMIT;");
  }

private:
  Database db_;
  std::unique_ptr<Database::Statement> insert_;
  std::size_t topics_{0};
  std::set<std::string> definitions_;
};

}  // namespace

std::unique_ptr<StorageReader> open_sqlite3_reader(const std::filesystem::path & file)
{
  if (!std::filesystem::is_regular_file(file)) {throw BagError(file.string() + ": no such file");}
  return std::make_unique<Sqlite3Reader>(file);
}

std::unique_ptr<StorageWriter> open_sqlite3_writer(const std::filesystem::path & file)
{
  return std::make_unique<Sqlite3Writer>(file);
}

}  // namespace fabl_dds_node::rosbag2
