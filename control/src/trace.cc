#include "nf/control/trace.h"

#include <Eigen/Core>
#include <algorithm>
#include <utility>

namespace nf {
namespace {

// Column buffers of destroyed traces, per thread (Trace's header comment). Sizes are kept, so that a
// buffer taken for the same number of rows needs no zeroing.
class ColumnPool {
 public:
  ~ColumnPool() { destroyed_ = true; }
  static ColumnPool* ForThisThread() {
    thread_local ColumnPool pool;
    return destroyed_ ? nullptr : &pool;  // a trace destroyed during thread exit frees normally
  }
  void Give(std::vector<double>* column) {
    const std::size_t bytes = column->capacity() * sizeof(double);
    if (bytes < kMinBytes || bytes_ + bytes > Trace::kPoolBytes) return;
    bytes_ += bytes;
    free_.push_back(std::move(*column));
    column->clear();
  }
  // Swaps into *column the pooled buffer of smallest capacity >= rows, if any.
  void Take(int rows, std::vector<double>* column) {
    auto best = free_.end();
    for (auto it = free_.begin(); it != free_.end(); ++it) {
      if (it->capacity() >= static_cast<std::size_t>(rows) &&
          (best == free_.end() || it->capacity() < best->capacity()))
        best = it;
    }
    if (best == free_.end()) return;
    bytes_ -= best->capacity() * sizeof(double);
    column->swap(*best);  // *best now holds the column's old (too small) buffer, dropped below
    std::swap(*best, free_.back());
    free_.pop_back();
  }

 private:
  static constexpr std::size_t kMinBytes = 16 << 10;  // small traces are cheap to allocate
  static thread_local bool destroyed_;
  std::vector<std::vector<double>> free_;
  std::size_t bytes_ = 0;
};
thread_local bool ColumnPool::destroyed_ = false;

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

Trace::~Trace() {
  ColumnPool* pool = ColumnPool::ForThisThread();
  if (pool == nullptr) return;
  for (auto* c : AllColumns()) pool->Give(c);
}

void Trace::TakeFromPool(int n, bool keep_rows) {
  ColumnPool* pool = ColumnPool::ForThisThread();
  if (pool == nullptr) return;
  for (auto* c : AllColumns()) {
    if (!c->empty() || c->capacity() >= static_cast<std::size_t>(n)) continue;
    pool->Take(n, c);
    if (!keep_rows) c->clear();
  }
}

void Trace::Reserve(int n) {
  TakeFromPool(n, /*keep_rows=*/false);
  for (auto* c : AllColumns()) c->reserve(n);
}

void Trace::Resize(int n) {
  Reserve(n);
  for (auto* c : AllColumns()) c->resize(n);
}

void Trace::ResizeForOverwrite(int n) {
  TakeFromPool(n, /*keep_rows=*/true);
  for (auto* c : AllColumns()) c->resize(n);  // zeroes only rows past the recycled buffer's old size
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
