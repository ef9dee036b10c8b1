#include "clone/clone_io.h"

#include <torch/serialize.h>
#include <torch/torch.h>

#include <sstream>

#include "common/atomic_file.h"
#include "common/errors.h"

namespace plcbc {

void save_clone(const PlcbcNetwork& net, const std::string& path) {
  torch::NoGradGuard no_grad;
  torch::serialize::OutputArchive archive;
  archive.write("format", torch::tensor({kCloneMagic, kCloneVersion}, torch::kLong));
  archive.write("H", -net->location->weight1.detach());
  archive.write("k", net->location->bias1.detach());
  archive.write("rows_per_region", torch::tensor(net->location->rows_per_region(), torch::kLong));
  archive.write("theta_min", net->location->theta_min);
  archive.write("theta_max", net->location->theta_max);
  archive.write("policy_weight", net->policy->weight.detach());
  archive.write("policy_bias", net->policy->bias.detach());
  archive.write("u_min", net->u_min);
  archive.write("u_max", net->u_max);
  archive.write("location_frozen",
                torch::tensor({static_cast<int64_t>(net->location_frozen())}, torch::kLong));
  std::ostringstream out;
  archive.save_to(out);
  write_file_atomic(path, out.str());
}

namespace {

torch::Tensor read_entry(torch::serialize::InputArchive& archive, const std::string& key,
                         const std::string& path, torch::ScalarType type) {
  torch::Tensor t;
  if (!archive.try_read(key, t))
    throw InputError(path + ": not a plcbc clone file (no '" + key + "' entry)");
  if (t.scalar_type() != type)
    throw InputError(path + ": entry '" + key + "' has type " +
                     std::string(c10::toString(t.scalar_type())) + ", expected " +
                     std::string(c10::toString(type)));
  return t;
}

}  // namespace

PlcbcNetwork load_clone(const std::string& path) {
  std::istringstream in(read_file(path));
  torch::serialize::InputArchive archive;
  try {
    archive.load_from(in);
  } catch (const c10::Error&) {
    throw InputError(path + ": not a torch archive (expected a NET.pt written by plcbc clone)");
  }
  const auto format = read_entry(archive, "format", path, torch::kLong);
  if (format.numel() != 2 || format[0].item<int64_t>() != kCloneMagic)
    throw InputError(path + ": 'format' is not the plcbc clone marker");
  if (format[1].item<int64_t>() == 1)
    throw InputError(path + ": clone format version 1 has no parameter box; since version 2 the "
                     "clone clips states to the law's box before locating them (the safe answer "
                     "outside the domain, docs/pwa.md). Rebuild it from its law: plcbc clone LAW -o " +
                     path);
  if (format[1].item<int64_t>() != kCloneVersion)
    throw InputError(path + ": clone format version " + std::to_string(format[1].item<int64_t>()) +
                     " is not supported (expected " + std::to_string(kCloneVersion) + ")");
  const auto rows_t = read_entry(archive, "rows_per_region", path, torch::kLong).contiguous();
  if (rows_t.dim() != 1) throw InputError(path + ": 'rows_per_region' must be 1-d");
  const std::vector<int64_t> rows(rows_t.data_ptr<int64_t>(),
                                  rows_t.data_ptr<int64_t>() + rows_t.numel());
  try {
    PlcbcNetwork net(LocationNetwork(read_entry(archive, "H", path, torch::kDouble),
                                     read_entry(archive, "k", path, torch::kDouble), rows,
                                     read_entry(archive, "theta_min", path, torch::kDouble),
                                     read_entry(archive, "theta_max", path, torch::kDouble)),
                     PolicyNetwork(read_entry(archive, "policy_weight", path, torch::kDouble),
                                   read_entry(archive, "policy_bias", path, torch::kDouble)),
                     read_entry(archive, "u_min", path, torch::kDouble),
                     read_entry(archive, "u_max", path, torch::kDouble));
    const auto frozen = read_entry(archive, "location_frozen", path, torch::kLong);
    if (frozen.numel() != 1) throw InputError("'location_frozen' must hold one value");
    if (frozen.item<int64_t>() == 0) net->unfreeze_location();
    return net;
  } catch (const InputError& e) {
    const std::string what = e.what();
    if (what.rfind(path, 0) == 0) throw;
    throw InputError(path + ": " + what);
  }
}

}  // namespace plcbc
