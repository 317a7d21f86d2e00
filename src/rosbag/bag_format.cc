#include "rosbag/bag_format.h"

#include <bzlib.h>
#include <roslz4/lz4s.h>

#include <utility>

#include "io/byte_io.h"

namespace adit {
namespace {

constexpr std::string_view kVersionLine = "#ROSBAG V2.0\n";

enum Op : std::uint8_t {
  kOpMessageData = 0x02,
  kOpBagHeader = 0x03,
  kOpIndexData = 0x04,
  kOpChunk = 0x05,
  kOpChunkInfo = 0x06,
  kOpConnection = 0x07,
};

// One record: its header fields (few; a vector is faster than a map) and its data.
struct Record {
  std::vector<std::pair<std::string_view, std::string_view>> fields;
  std::string_view data;

  bool Find(std::string_view name, std::string_view* value) const {
    for (const auto& [field_name, field_value] : fields) {
      if (field_name == name) {
        *value = field_value;
        return true;
      }
    }
    return false;
  }
  bool U32(std::string_view name, std::uint32_t* v) const {
    std::string_view value;
    return Find(name, &value) && value.size() == 4 && ByteReader(value).U32(v);
  }
  bool Time(std::string_view name, BagTime* t) const {
    std::string_view value;
    if (!Find(name, &value) || value.size() != 8) return false;
    ByteReader r(value);
    return r.U32(&t->sec) && r.U32(&t->nsec);
  }
};

// Header fields: uint32 length, then "name=value" (the value may be binary).
bool ParseFields(std::string_view header, std::vector<std::pair<std::string_view, std::string_view>>* fields,
                 std::string* why) {
  ByteReader r(header);
  fields->clear();
  while (r.remaining() > 0) {
    std::uint32_t length = 0;
    std::string_view field;
    if (!r.U32(&length) || !r.Bytes(length, &field)) {
      *why = "a header field runs past the end of its header";
      return false;
    }
    const std::size_t equals = field.find('=');
    if (equals == std::string_view::npos) {
      *why = "a header field has no '='";
      return false;
    }
    fields->emplace_back(field.substr(0, equals), field.substr(equals + 1));
  }
  return true;
}

bool ReadRecord(ByteReader& r, Record* record, std::uint8_t* op, std::string* why) {
  std::uint32_t header_length = 0, data_length = 0;
  std::string_view header;
  if (!r.U32(&header_length) || !r.Bytes(header_length, &header) || !r.U32(&data_length) ||
      !r.Bytes(data_length, &record->data)) {
    *why = "cut short: the bag ends inside a record (a recording that did not finish?)";
    return false;
  }
  if (!ParseFields(header, &record->fields, why)) return false;
  std::string_view op_value;
  if (!record->Find("op", &op_value) || op_value.size() != 1) {
    *why = "a record without a one-byte 'op' field";
    return false;
  }
  *op = static_cast<std::uint8_t>(op_value[0]);
  return true;
}

Status Decompress(const Record& chunk, std::string* out) {
  std::string_view compression;
  std::uint32_t size = 0;
  if (!chunk.Find("compression", &compression) || !chunk.U32("size", &size)) {
    return Error{"a chunk without 'compression' and 'size'"};
  }
  if (size > kMaxBagChunkBytes) return Error{"a chunk of " + std::to_string(size) + " bytes, above 256 MiB"};
  out->assign(size, '\0');
  // Both C APIs take non-const input they do not write to.
  char* input = const_cast<char*>(chunk.data.data());
  const auto input_size = static_cast<unsigned int>(chunk.data.size());
  unsigned int output_size = size;
  if (compression == "none") {
    if (chunk.data.size() != size) return Error{"an uncompressed chunk whose size field disagrees with its data"};
    out->assign(chunk.data);
  } else if (compression == "bz2") {
    const int rc = BZ2_bzBuffToBuffDecompress(out->data(), &output_size, input, input_size, 0, 0);
    if (rc != BZ_OK) return Error{"a bz2 chunk that does not decompress (bzip2 error " + std::to_string(rc) + ")"};
  } else if (compression == "lz4") {
    const int rc = roslz4_buffToBuffDecompress(input, input_size, out->data(), &output_size);
    if (rc != ROSLZ4_OK) return Error{"an lz4 chunk that does not decompress (roslz4 error " + std::to_string(rc) + ")"};
  } else {
    return Error{"a chunk compressed with '" + std::string(compression.substr(0, 16)) + "', not none, bz2 or lz4"};
  }
  if (output_size != size) return Error{"a chunk that decompresses to fewer bytes than its size field"};
  return std::nullopt;
}

// Records the connection: topic from the record header, type and md5sum from the
// connection header in its data. The first record of an id wins (rosbag repeats them).
Status AddConnection(const Record& record, BagRecords* bag) {
  BagConnection c;
  std::string_view topic, type, md5sum;
  if (!record.U32("conn", &c.id) || !record.Find("topic", &topic)) return Error{"a connection without conn and topic"};
  Record header;
  std::string why;
  if (!ParseFields(record.data, &header.fields, &why)) return Error{"a connection header where " + why};
  if (!header.Find("type", &type) || !header.Find("md5sum", &md5sum)) {
    return Error{"a connection header without type and md5sum"};
  }
  c.topic = std::string(topic);
  c.type = std::string(type);
  c.md5sum = std::string(md5sum);
  bag->connections.emplace(c.id, std::move(c));
  return std::nullopt;
}

Status AddMessage(const Record& record, BagRecords* bag) {
  BagMessage m;
  if (!record.U32("conn", &m.connection) || !record.Time("time", &m.receive_time)) {
    return Error{"a message without conn and time"};
  }
  m.data = record.data;
  bag->messages.push_back(m);
  return std::nullopt;
}

// The records of one decompressed chunk: connections and messages.
Status ParseChunk(std::string_view chunk, BagRecords* bag) {
  ByteReader r(chunk);
  Record record;
  std::string why;
  while (r.remaining() > 0) {
    const std::size_t offset = r.pos();
    std::uint8_t op = 0;
    Status status;
    if (!ReadRecord(r, &record, &op, &why)) {
      status = Error{why};
    } else if (op == kOpConnection) {
      status = AddConnection(record, bag);
    } else if (op == kOpMessageData) {
      status = AddMessage(record, bag);
    }
    if (status) return Error{"offset " + std::to_string(offset) + ": " + status->message};
  }
  return std::nullopt;
}

Status ParseFileRecord(std::uint8_t op, const Record& record, BagRecords* bag, std::size_t* total_bytes) {
  switch (op) {
    case kOpBagHeader: {
      std::string_view encryptor;
      if (record.Find("encryptor", &encryptor) && !encryptor.empty()) {
        return Error{"an encrypted bag (" + std::string(encryptor.substr(0, 64)) + "): not supported"};
      }
      return std::nullopt;
    }
    case kOpChunk: {
      std::string chunk;
      if (auto error = Decompress(record, &chunk)) return error;
      *total_bytes += chunk.size();
      if (*total_bytes > kMaxBagBytes) return Error{"more than 2 GiB of decompressed chunks"};
      bag->chunks.push_back(std::move(chunk));
      if (auto error = ParseChunk(bag->chunks.back(), bag)) return Error{"in the chunk, " + error->message};
      return std::nullopt;
    }
    case kOpConnection: return AddConnection(record, bag);
    case kOpMessageData: return AddMessage(record, bag);
    default: return std::nullopt;  // index data, chunk info, and ops of later versions
  }
}

}  // namespace

Outcome<BagRecords> ParseBagRecords(std::string_view bytes, const std::string& name) {
  if (bytes.substr(0, kVersionLine.size()) != kVersionLine) {
    if (bytes.substr(0, 9) == "#ROSBAG V") return Error{name + ": a bag of another version than 2.0"};
    return Error{name + ": not a ROS bag (it does not start with \"#ROSBAG V2.0\")"};
  }
  BagRecords bag;
  ByteReader r(bytes.substr(kVersionLine.size()));
  Record record;
  std::string why;
  std::size_t total_bytes = 0;
  while (r.remaining() > 0) {
    const std::size_t offset = kVersionLine.size() + r.pos();
    std::uint8_t op = 0;
    if (!ReadRecord(r, &record, &op, &why)) return Error{name + ": byte " + std::to_string(offset) + ": " + why};
    if (auto error = ParseFileRecord(op, record, &bag, &total_bytes)) {
      return Error{name + ": byte " + std::to_string(offset) + ": " + error->message};
    }
  }
  // Every message must belong to a connection the bag defines.
  for (const BagMessage& m : bag.messages) {
    if (bag.connections.count(m.connection) == 0) {
      return Error{name + ": a message of connection " + std::to_string(m.connection) + ", which the bag never defines"};
    }
  }
  return bag;
}

}  // namespace adit
