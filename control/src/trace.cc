#include "nf/control/trace.h"

#include <Eigen/Core>

namespace nf {
namespace {
CsvTable MakeTable(const std::vector<std::string>& names,
                   const std::vector<const std::vector<double>*>& cols) {
  const int n = cols.empty() ? 0 : static_cast<int>(cols[0]->size());
  Eigen::MatrixXd values(n, static_cast<int>(cols.size()));
  for (int c = 0; c < static_cast<int>(cols.size()); ++c) {
    for (int r = 0; r < n; ++r) values(r, c) = (*cols[c])[r];
  }
  return CsvTable(names, std::move(values));
}
}  // namespace

std::array<std::vector<double>*, 12> Trace::AllColumns() {
  return {&t,
          &y_ref,
          &y,
          &v,
          &omega_ref,
          &omega,
          &omega_p,
          &omega_comp,
          &p_load,
          &y_sensor,
          &v_sensor,
          &omega_sensor};
}

void Trace::Reserve(int n) {
  for (auto* c : AllColumns()) c->reserve(n);
}

void Trace::Resize(int n) {
  for (auto* c : AllColumns()) c->resize(n);
}

void Trace::Clear() {
  for (auto* c : AllColumns()) c->clear();
}

const std::vector<std::string>& Trace::Columns() {
  static const std::vector<std::string> columns = {
      "t", "y_ref", "y", "v", "omega_ref", "omega", "omega_p", "omega_comp", "p_load"};
  return columns;
}

CsvTable Trace::ToTable() const {
  return MakeTable(Columns(), {&t, &y_ref, &y, &v, &omega_ref, &omega, &omega_p, &omega_comp, &p_load});
}

void Trace::WriteCsv(const std::string& path) const { ToTable().Write(path); }

CsvTable Trace::SensorTable() const {
  return MakeTable({"t", "y_ref", "omega", "v", "y"}, {&t, &y_ref, &omega_sensor, &v_sensor, &y_sensor});
}

Trace Trace::FromTable(const CsvTable& table) {
  Trace trace;
  const auto cols = trace.AllColumns();
  for (size_t c = 0; c < Columns().size(); ++c) {
    const Eigen::VectorXd col = table.Column(Columns()[c]);
    cols[c]->assign(col.data(), col.data() + col.size());
  }
  return trace;
}

}  // namespace nf
