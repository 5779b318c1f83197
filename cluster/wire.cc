#include "cluster/wire.h"

#include <cstdint>
#include <cstring>
#include <stdexcept>

namespace dasr::cluster {
namespace {

template <class T>
void Put(std::string* out, const T& value) {
  out->append(reinterpret_cast<const char*>(&value), sizeof(T));
}
void PutString(std::string* out, const std::string& s) {
  Put<std::uint64_t>(out, s.size());
  out->append(s);
}

struct Reader {
  const std::string& bytes;
  std::size_t at = 0;
  template <class T>
  T Get() {
    if (at + sizeof(T) > bytes.size()) throw std::runtime_error("MPI message truncated");
    T value;
    std::memcpy(&value, bytes.data() + at, sizeof(T));
    at += sizeof(T);
    return value;
  }
  std::string GetString() {
    const std::uint64_t n = Get<std::uint64_t>();
    if (at + n > bytes.size()) throw std::runtime_error("MPI message truncated");
    std::string s = bytes.substr(at, n);
    at += n;
    return s;
  }
};

std::string Encode(const TrialOutput& output) {
  const Ledger::Row& r = output.row;
  std::string out;
  out.reserve(256 + r.inputs.size() + r.u.size() + r.margins.size() + output.series.size() + 8 * r.metrics.size());
  Put<std::int64_t>(&out, r.trial);
  PutString(&out, r.outcome);
  PutString(&out, r.detail);
  PutString(&out, r.inputs);
  PutString(&out, r.u);
  Put<std::uint64_t>(&out, r.metrics.size());
  for (const double x : r.metrics) Put<double>(&out, x);
  Put<std::uint64_t>(&out, r.texts.size());
  for (const std::string& text : r.texts) PutString(&out, text);
  PutString(&out, r.margins);
  PutString(&out, output.series);
  return out;
}

TrialOutput Decode(const std::string& bytes) {
  Reader in{bytes};
  TrialOutput output;
  Ledger::Row& r = output.row;
  r.trial = in.Get<std::int64_t>();
  r.outcome = in.GetString();
  r.detail = in.GetString();
  r.inputs = in.GetString();
  r.u = in.GetString();
  const std::uint64_t n = in.Get<std::uint64_t>();
  if (n > bytes.size()) throw std::runtime_error("MPI message malformed");
  for (std::uint64_t i = 0; i < n; ++i) r.metrics.push_back(in.Get<double>());
  const std::uint64_t texts = in.Get<std::uint64_t>();
  if (texts > bytes.size()) throw std::runtime_error("MPI message malformed");
  for (std::uint64_t i = 0; i < texts; ++i) r.texts.push_back(in.GetString());
  r.margins = in.GetString();
  output.series = in.GetString();
  if (in.at != bytes.size()) throw std::runtime_error("MPI message has trailing bytes");
  return output;
}

}  // namespace

std::string EncodeBatch(const std::vector<TrialOutput>& outputs) {
  std::string out;
  Put<std::uint64_t>(&out, outputs.size());
  for (const TrialOutput& o : outputs) PutString(&out, Encode(o));
  return out;
}

std::vector<TrialOutput> DecodeBatch(const std::string& bytes) {
  Reader in{bytes};
  std::vector<TrialOutput> outputs;
  const std::uint64_t n = in.Get<std::uint64_t>();
  for (std::uint64_t i = 0; i < n; ++i) outputs.push_back(Decode(in.GetString()));
  if (in.at != bytes.size()) throw std::runtime_error("MPI message has trailing bytes");
  return outputs;
}

std::string EncodeTexts(const std::map<std::string, std::string>& texts) {
  std::string out;
  Put<std::uint64_t>(&out, texts.size());
  for (const auto& [name, text] : texts) PutString(&out, name), PutString(&out, text);
  return out;
}

std::map<std::string, std::string> DecodeTexts(const std::string& bytes) {
  Reader in{bytes};
  std::map<std::string, std::string> texts;
  const std::uint64_t n = in.Get<std::uint64_t>();
  for (std::uint64_t i = 0; i < n; ++i) {
    std::string name = in.GetString();
    texts[name] = in.GetString();
  }
  return texts;
}

}  // namespace dasr::cluster
