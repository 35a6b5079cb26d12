#pragma once
// The evolving state of a run beyond the grains, as named arrays of doubles:
// what each part (engine, multibody, body layer, measurements, loop) needs to
// continue bit for bit. A checkpoint stores it beside the grains
// (io/grainfile.hpp, /state/<name>). Counters are stored as doubles, exact up
// to 2^53.
#include <map>
#include <string>
#include <vector>

#include "sandfish/errors.hpp"

namespace sandfish {

class StateMap {
 public:
  void put(const std::string& name, std::vector<double> v) { v_[name] = std::move(v); }
  void put(const std::string& name, double x) { v_[name] = {x}; }
  bool has(const std::string& name) const { return v_.count(name) > 0; }
  const std::vector<double>& vec(const std::string& name) const {
    const auto it = v_.find(name);
    if (it == v_.end())
      throw IoError("checkpoint: no state '" + name +
                    "' (written by another version or another kind; run without --resume)");
    return it->second;
  }
  double get(const std::string& name) const {
    const auto& v = vec(name);
    if (v.size() != 1) throw IoError("checkpoint: state '" + name + "' is not a scalar");
    return v[0];
  }
  // A vector of exactly n values.
  const std::vector<double>& vec(const std::string& name, std::size_t n) const {
    const auto& v = vec(name);
    if (v.size() != n)
      throw IoError("checkpoint: state '" + name + "' holds " + std::to_string(v.size()) +
                    " values, expected " + std::to_string(n));
    return v;
  }
  const std::map<std::string, std::vector<double>>& all() const { return v_; }
  bool empty() const { return v_.empty(); }

 private:
  std::map<std::string, std::vector<double>> v_;
};

}  // namespace sandfish
