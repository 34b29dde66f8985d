// Internal to cluster/: the message tags and the little-endian framing shared by rank 0
// (mpi_backend.cpp) and the workers (worker.cpp). Every message is a byte buffer (MPI_BYTE).
//
//   Hello   worker -> 0   build identity
//   Verdict 0 -> worker   1 byte (1 welcome, 0 refused) + message text
//   Task    0 -> worker   u64 task version, then the task's wire form
//   Chunk   0 -> worker   u64 batch, u64 task version, u64 first job, u64 count, then per job
//                         u64 length + the controller's wire form
//   Result  worker -> 0   u64 batch, u64 first job, u64 count, then per job u8 ok +
//                         u64 length + the run record's wire form (ok) or an error text
//   Stop    0 -> worker   empty
#pragma once

#include <mpi.h>

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>

namespace evo::cluster::detail {

/// Message tags.
enum Tag : int { kHello = 101, kVerdict = 102, kTask = 103, kChunk = 104, kResult = 105, kStop = 106 };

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
};

/// Receives the message `status` announced (after a probe) into `buf`.
inline void receive(const MPI_Status& status, std::string& buf) {
  int n = 0;
  MPI_Get_count(&status, MPI_BYTE, &n);
  buf.resize(static_cast<size_t>(n));
  MPI_Recv(buf.data(), n, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
}

/// Sends a whole buffer, blocking.
inline void send(const std::string& buf, int dest, int tag) {
  MPI_Send(buf.data(), static_cast<int>(buf.size()), MPI_BYTE, dest, tag, MPI_COMM_WORLD);
}

}  // namespace evo::cluster::detail
