// A training run's checkpoint file (DIR/checkpoint.bin): the tagged binary
// sections of agent/data/binary_io.h, then a checksum of every byte before it,
// so that a damaged or truncated file is refused as a whole rather than
// resumed with some field silently wrong.
//
// Each component lists its fields once, in a Visit(Archive&) that both
// writes and reads: CheckpointWriter and CheckpointReader give the same calls
// (Pod, Bool, Rng, Tag, and Section for objects with their own Save/Load).
#pragma once

#include <cstdint>
#include <random>
#include <sstream>
#include <string>

#include "agent/data/binary_io.h"

namespace m3po::agent {

// FNV-1a over bytes: cheap, and any flipped or missing byte changes it.
std::uint64_t Checksum(const std::string& bytes);

// Returns bytes followed by their checksum.
std::string WithChecksum(std::string bytes);
// The bytes without their checksum; throws std::runtime_error naming `what`
// if the file is too short or the checksum does not match.
std::string VerifiedBody(const std::string& file, const std::string& what);

class CheckpointWriter {
 public:
  explicit CheckpointWriter(BinaryWriter& w) : w_(w) {}
  template <typename T>
  void Pod(T& v) {
    w_.Pod(v);
  }
  void Bool(bool& v) { w_.Pod(static_cast<std::uint8_t>(v)); }
  void Rng(std::mt19937_64& g, const char*) {
    std::ostringstream s;
    s << g;
    w_.String(s.str());
  }
  void Tag(const char* tag) { w_.Tag(tag); }
  // An object with Save(BinaryWriter&) and Load(BinaryReader&).
  template <typename T>
  void Section(T& object) {
    object.Save(w_);
  }
  BinaryWriter& writer() { return w_; }

 private:
  BinaryWriter& w_;
};

class CheckpointReader {
 public:
  explicit CheckpointReader(BinaryReader& r) : r_(r) {}
  template <typename T>
  void Pod(T& v) {
    v = r_.Pod<T>();
  }
  void Bool(bool& v) {
    const std::uint8_t b = r_.Pod<std::uint8_t>();
    if (b > 1) r_.Fail("a flag holds " + std::to_string(b));
    v = b != 0;
  }
  // what: names the generator in the error for a damaged state.
  void Rng(std::mt19937_64& g, const char* what) {
    std::istringstream s(r_.String());
    s >> g;
    if (!s) r_.Fail(std::string("bad ") + what + " state");
  }
  void Tag(const char* tag) { r_.Tag(tag); }
  template <typename T>
  void Section(T& object) {
    object.Load(r_);
  }
  BinaryReader& reader() { return r_; }

 private:
  BinaryReader& r_;
};

}  // namespace m3po::agent
