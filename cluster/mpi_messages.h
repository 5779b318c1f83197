#pragma once

// The MPI messages the campaign runners share (cluster/mpi_campaign.cc, cluster/mpi_subset.cc).
// Internal to cluster/; only a rank's main thread calls them (MPI_THREAD_FUNNELED).

#include <mpi.h>

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>

#include "common/input_error.h"

namespace dasr::cluster {

// The message `probed` found, as bytes.
inline std::string ReceiveBytes(const MPI_Status& probed) {
  int count = 0;
  MPI_Get_count(&probed, MPI_BYTE, &count);
  std::string bytes(static_cast<std::size_t>(count), '\0');
  MPI_Recv(bytes.data(), count, MPI_BYTE, probed.MPI_SOURCE, probed.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return bytes;
}

// `text` as rank 0 has it, on every rank.
inline std::string Broadcast(std::string text) {
  std::uint64_t size = text.size();
  MPI_Bcast(&size, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
  text.resize(size);
  MPI_Bcast(text.data(), static_cast<int>(size), MPI_BYTE, 0, MPI_COMM_WORLD);
  return text;
}

// Runs `f` on rank 0: "" if it succeeded, else the error as "I<message>" for an InputError (exit
// code 2) or "E<message>" for any other failure (exit code 1), to broadcast.
inline std::string Attempt(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return std::string("I") + e.what();
  } catch (const std::exception& e) {
    return std::string("E") + e.what();
  }
  return "";
}

// Throws on every rank what Attempt caught on rank 0.
inline void RethrowEverywhere(const std::string& error) {
  if (error.empty()) return;
  if (error[0] == 'I') throw InputError(error.substr(1));
  throw std::runtime_error(error.substr(1));
}

}  // namespace dasr::cluster
