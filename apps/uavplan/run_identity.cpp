#include "run_identity.hpp"

#include <openssl/evp.h>

#include <array>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <vector>

namespace uavplan::cli {

namespace {

// The hex of a digest.
std::string hex_of(const unsigned char* digest, unsigned int size) {
  std::string hex;
  char two[3];
  for (unsigned int i = 0; i < size; ++i) {
    std::snprintf(two, sizeof two, "%02x", digest[i]);
    hex += two;
  }
  return hex;
}

std::string& stored_command_line() {
  static std::string line;
  return line;
}

// An argument as a reader of the report would type it: plain when it is
// plain, else in single quotes. (Display only: nothing ever runs it.)
std::string quoted(const std::string& arg) {
  const bool plain = !arg.empty() && arg.find_first_not_of(
                                         "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                         "0123456789-_=./:,+@%") == std::string::npos;
  if (plain) return arg;
  std::string out(1, '\'');
  for (char ch : arg) {
    if (ch == '\'')
      out.append("'\\''");
    else
      out.push_back(ch);
  }
  out.push_back('\'');
  return out;
}

}  // namespace

void remember_command_line(int argc, const char* const* argv) {
  std::string line = "uavplan";
  for (int i = 1; i < argc; ++i) line.append(1, ' ').append(quoted(argv[i]));
  stored_command_line() = line;
}

std::string sha256_hex(const std::string& bytes) {
  std::array<unsigned char, EVP_MAX_MD_SIZE> digest{};
  unsigned int size = 0;
  if (EVP_Digest(bytes.data(), bytes.size(), digest.data(), &size, EVP_sha256(), nullptr) != 1)
    throw std::runtime_error("SHA-256 failed");
  return hex_of(digest.data(), size);
}

namespace {
// A file's SHA-256 read in pieces (a DEM may be hundreds of MB), or empty.
std::string file_sha256(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  const std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)> ctx(EVP_MD_CTX_new(), EVP_MD_CTX_free);
  if (!ctx || EVP_DigestInit_ex(ctx.get(), EVP_sha256(), nullptr) != 1) return {};
  std::vector<char> buffer(1 << 16);
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    if (in.gcount() > 0 && EVP_DigestUpdate(ctx.get(), buffer.data(), static_cast<std::size_t>(in.gcount())) != 1)
      return {};
  }
  if (in.bad()) return {};
  std::array<unsigned char, EVP_MAX_MD_SIZE> digest{};
  unsigned int size = 0;
  if (EVP_DigestFinal_ex(ctx.get(), digest.data(), &size) != 1) return {};
  return hex_of(digest.data(), size);
}
}  // namespace

void identify_inputs(RunIdentity& id, const std::vector<std::string>& files) {
  id.inputs_sha256.clear();
  for (const auto& f : files) {
    const std::string hash = file_sha256(f);
    id.inputs_sha256.emplace_back(f, hash.empty() ? "(could not be read again)" : hash);
  }
}

RunIdentity identify_run(const std::string& mission_file, const std::string& mission_text) {
  RunIdentity id;
  id.version = std::string("uavplan ") + UAVPLAN_VERSION;
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char when[32];
  std::strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", &utc);
  id.generated_utc = when;
  id.mission_file = mission_file;
  id.mission_sha256 = sha256_hex(mission_text);
  id.command_line = stored_command_line();
  id.planned_by = "this process";
  return id;
}

}  // namespace uavplan::cli
