#include "agent/checkpoint.h"

#include <cstring>
#include <stdexcept>

namespace m3po::agent {

std::uint64_t Checksum(const std::string& bytes) {
  std::uint64_t h = 0xcbf29ce484222325ull;  // FNV-1a's 64-bit offset basis and prime.
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h;
}

std::string WithChecksum(std::string bytes) {
  const std::uint64_t h = Checksum(bytes);
  char tail[sizeof h];
  std::memcpy(tail, &h, sizeof h);
  bytes.append(tail, sizeof h);
  return bytes;
}

std::string VerifiedBody(const std::string& file, const std::string& what) {
  std::uint64_t stored = 0;
  if (file.size() < sizeof stored) throw std::runtime_error(what + ": too short to be a checkpoint");
  std::string body = file.substr(0, file.size() - sizeof stored);
  std::memcpy(&stored, file.data() + body.size(), sizeof stored);
  if (stored != Checksum(body)) {
    throw std::runtime_error(what + ": checksum mismatch (the file is damaged or was not written by m3po; "
                                    "the run cannot resume from it)");
  }
  return body;
}

}  // namespace m3po::agent
