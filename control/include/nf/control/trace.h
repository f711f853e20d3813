// The record of a closed-loop (or open-loop) run, one row per controller sample.
//
// CSV columns, exactly and in this order (Trace::Columns()):
//   t [s], y_ref [m], y [m], v [m/s], omega_ref [rpm], omega [rpm], omega_p [rpm], omega_comp [rpm],
//   p_load [bar]
// y, v, omega and p_load are the true plant values at the sampling instant t; omega_ref, omega_p and
// omega_comp are the command computed at t and held until t + T. The sensor values the controller saw
// are kept too (y_sensor, v_sensor, omega_sensor) for the training-data files of Fig. 13.
//
// Memory: a destroyed trace hands its column buffers to a pool of the thread that destroys it (at most
// kPoolBytes per thread), and a trace that grows from empty takes them back from its thread's pool. A
// process that simulates many runs (sweeps, compare, benchmarks) so reuses memory that is already mapped
// instead of faulting in, zeroing and returning a fresh megabyte per 10 s run, which on a virtual machine
// cost more than the simple plant's whole simulation.
#ifndef NF_CONTROL_TRACE_H_
#define NF_CONTROL_TRACE_H_

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "nf/core/io/csv_table.h"

namespace nf {

struct Trace {
  // Upper bound of the column memory a thread's pool keeps [bytes].
  static constexpr std::size_t kPoolBytes = std::size_t{64} << 20;

  Trace() = default;
  Trace(const Trace&) = default;
  Trace(Trace&&) = default;
  Trace& operator=(const Trace&) = default;
  Trace& operator=(Trace&&) = default;
  ~Trace();

  std::vector<double> t, y_ref, y, v, omega_ref, omega, omega_p, omega_comp, p_load;
  std::vector<double> y_sensor, v_sensor, omega_sensor;

  int size() const { return static_cast<int>(t.size()); }
  void Reserve(int n);
  // Every column to n rows (capacity kept when it suffices; new rows are 0).
  void Resize(int n);
  // Every column to n rows, for a writer that then sets every row: rows past a column's old size hold
  // unspecified values (recycled memory is not zeroed).
  void ResizeForOverwrite(int n);
  // Empties every column (capacity kept).
  void Clear();

  // {"t","y_ref","y","v","omega_ref","omega","omega_p","omega_comp","p_load"}.
  static const std::vector<std::string>& Columns();
  // The nine columns above.
  CsvTable ToTable() const;
  // Atomic write of ToTable().
  void WriteCsv(const std::string& path) const;
  // Training-data layout: t, y_ref, omega, v, y with the SENSOR values (Fig. 13, section 5.1).
  CsvTable SensorTable() const;
  // Reads a trace CSV (the nine columns, any extra columns ignored; sensor vectors left empty).
  static Trace FromTable(const CsvTable& table);

 private:
  // Every column: the nine of Columns() in their order, then the three sensor columns.
  std::array<std::vector<double>*, 12> AllColumns();
  // Each empty column with capacity < n takes a buffer from this thread's pool; with keep_rows it keeps
  // the buffer's old rows (for ResizeForOverwrite), otherwise it is emptied.
  void TakeFromPool(int n, bool keep_rows);
};

}  // namespace nf

#endif  // NF_CONTROL_TRACE_H_
