#include "planning/ilp_cover.hpp"

#include <glpk.h>

#include <algorithm>
#include <memory>
#include <stdexcept>
#include <string>

namespace lookout::planning {

SetCoverResult ilp_cover(const SetCoverInstance& instance, const IlpOptions& options) {
  validate(instance);
  std::vector<std::vector<int>> holders(instance.num_elements);
  for (std::size_t s = 0; s < instance.sets.size(); ++s)
    for (std::uint32_t e : instance.sets[s]) holders[e].push_back(static_cast<int>(s) + 1);
  std::unique_ptr<glp_prob, decltype(&glp_delete_prob)> lp(glp_create_prob(), &glp_delete_prob);
  glp_set_obj_dir(lp.get(), GLP_MIN);
  const int n_sets = static_cast<int>(instance.sets.size());
  if (n_sets > 0) glp_add_cols(lp.get(), n_sets);
  for (int c = 1; c <= n_sets; ++c) {
    glp_set_col_kind(lp.get(), c, GLP_BV);
    glp_set_obj_coef(lp.get(), c, 1.0);
  }
  std::vector<double> ones;
  for (std::size_t e = 0; e < instance.num_elements; ++e) {
    if (holders[e].empty()) continue;
    const int row = glp_add_rows(lp.get(), 1);
    const double need = std::min<double>(instance.required, holders[e].size());
    glp_set_row_bnds(lp.get(), row, GLP_LO, need, 0.0);
    std::vector<int> idx{0};
    idx.insert(idx.end(), holders[e].begin(), holders[e].end());
    ones.assign(idx.size(), 1.0);
    glp_set_mat_row(lp.get(), row, static_cast<int>(holders[e].size()), idx.data(), ones.data());
  }
  std::vector<std::size_t> chosen;
  if (n_sets > 0 && glp_get_num_rows(lp.get()) > 0) {
    glp_iocp parm;
    glp_init_iocp(&parm);
    parm.presolve = GLP_ON;
    parm.msg_lev = GLP_MSG_OFF;
    parm.tm_lim = static_cast<int>(std::min(options.time_limit_seconds * 1000.0, 2.0e9));
    const int rc = glp_intopt(lp.get(), &parm);
    const int status = glp_mip_status(lp.get());
    if (rc != 0 || status != GLP_OPT)
      throw std::runtime_error("ilp cover: GLPK found no proven optimum (glp_intopt " +
                               std::to_string(rc) + ", status " + std::to_string(status) + ")");
    for (int c = 1; c <= n_sets; ++c)
      if (glp_mip_col_val(lp.get(), c) > 0.5) chosen.push_back(static_cast<std::size_t>(c - 1));
  }
  std::stable_sort(chosen.begin(), chosen.end(), [&](std::size_t a, std::size_t b) {
    return instance.sets[a].size() > instance.sets[b].size();
  });
  return account(instance, std::move(chosen));
}

}  // namespace lookout::planning
