// Internal to cluster/: the message tags and the little-endian framing shared by rank 0
// (mpi_backend.cpp) and the workers (worker.cpp). Every message is a byte buffer (MPI_BYTE).
//
//   Challenge 0 -> worker 16-byte nonce, fresh per job
//   Hello   worker -> 0   u64 length + build identity text, then the 32-byte answer:
//                         SHA-256(nonce, identity, SHA-256 of the worker's own executable file)
//   Verdict 0 -> worker   1 byte (1 welcome, 0 refused) + message text
//   Task    0 -> worker   u64 task version, then the task's wire form
//   Chunk   0 -> worker   u64 batch, u64 task version, u64 first job, u64 count, then per job
//                         u64 length + the controller's wire form
//   Result  worker -> 0   u64 batch, u64 first job, u64 count, then per job u8 ok +
//                         u64 length + the run record's wire form (ok) or an error text
//   Alive   worker -> 0   empty: sent every second while a worker evaluates a chunk, so rank 0
//                         can tell a slow worker from a silent one (EVO_MPI_TIMEOUT)
//   Stop    0 -> worker   empty
// Every index and length a message carries is checked against what was sent (rank 0) or the
// message's own size (workers); a malformed message ends the job naming the rank (abort_job).
#pragma once

#include <mpi.h>

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>

namespace evo::cluster::detail {

/// Message tags.
enum Tag : int {
  kHello = 101,
  kVerdict = 102,
  kTask = 103,
  kChunk = 104,
  kResult = 105,
  kStop = 106,
  kChallenge = 107,
  kAlive = 108
};

/// The nonce's size in a Challenge message.
constexpr size_t kNonceBytes = 16;
/// The answer's size in a Hello message.
constexpr size_t kAnswerBytes = 32;
/// The largest Hello message rank 0 accepts (an identity is a few hundred bytes).
constexpr int kMaxHelloBytes = 64 * 1024;

/// Appends a u64.
inline void put_u64(std::string& out, uint64_t v) {
  char b[8];
  std::memcpy(b, &v, 8);
  out.append(b, 8);
}
/// Appends a length-prefixed byte string.
inline void put_bytes(std::string& out, std::string_view s) {
  put_u64(out, s.size());
  out.append(s);
}

/// Reads a framed buffer front to back; throws std::runtime_error if it is too short.
struct Cursor {
  std::string_view in;
  size_t at = 0;
  uint64_t u64() {
    if (in.size() - at < 8) throw std::runtime_error("cluster: truncated message");
    uint64_t v;
    std::memcpy(&v, in.data() + at, 8);
    at += 8;
    return v;
  }
  uint8_t u8() {
    if (in.size() - at < 1) throw std::runtime_error("cluster: truncated message");
    return static_cast<uint8_t>(in[at++]);
  }
  std::string_view bytes() {
    const uint64_t n = u64();
    if (n > in.size() - at) throw std::runtime_error("cluster: truncated message");
    std::string_view s = in.substr(at, n);
    at += n;
    return s;
  }
  /// The next `n` bytes.
  std::string_view raw(size_t n) {
    if (n > in.size() - at) throw std::runtime_error("cluster: truncated message");
    std::string_view s = in.substr(at, n);
    at += n;
    return s;
  }
  /// Bytes not read yet.
  size_t left() const { return in.size() - at; }
  /// Throws unless every byte was read.
  void end() const {
    if (at != in.size()) throw std::runtime_error("cluster: " + std::to_string(in.size() - at) + " bytes after the message's end");
  }
};

/// Prints `message` (and, on rank 0, which checkpoint to resume from) to stderr and ends the
/// whole job with MPI_Abort(`code`) (job.cpp).
[[noreturn]] void abort_job(const std::string& message, int code);

/// The SHA-256 of the file `path` (32 bytes), or of the text "unreadable" if it cannot be read
/// (job.cpp).
std::string file_digest(const char* path);

/// The Hello answer to `nonce`: SHA-256(nonce, the length-prefixed identity, the file digest of
/// the rank's own executable), 32 bytes (job.cpp).
std::string handshake_answer(std::string_view nonce, const std::string& identity, const std::string& executable_digest);

/// Polls (MPI_Iprobe, sleeping 20 us growing to 2 ms) for a message from `source` with
/// `tag` for up to `seconds`; true (and `st` set) once one is there.
bool probe_for(int source, int tag, double seconds, MPI_Status& st);

/// Receives the message `status` announced (after a probe) into `buf`; throws (leaving the
/// message unreceived: the caller ends the job) if its size is undefined or above `max_bytes`.
inline void receive(const MPI_Status& status, std::string& buf, int max_bytes = -1) {
  int n = 0;
  MPI_Get_count(&status, MPI_BYTE, &n);
  if (n < 0 || n == MPI_UNDEFINED || (max_bytes >= 0 && n > max_bytes)) {
    throw std::runtime_error("cluster: a message of " + std::to_string(n) + " bytes, above the limit of " +
                             std::to_string(max_bytes));
  }
  buf.resize(static_cast<size_t>(n));
  MPI_Recv(buf.data(), n, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
}

/// Sends a whole buffer, blocking.
inline void send(const std::string& buf, int dest, int tag) {
  MPI_Send(buf.data(), static_cast<int>(buf.size()), MPI_BYTE, dest, tag, MPI_COMM_WORLD);
}

}  // namespace evo::cluster::detail
