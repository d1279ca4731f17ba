// The ranks of an MPI run. Every rank holds the whole state and takes
// every per-particle step on it; the pair loops are split between the
// ranks by cell layers (each cell's pairs go to one rank), and what they
// add up is summed over the ranks in integers. Integer sums do not depend
// on the order or the split, so a run has the same bits for any rank
// count, as for any thread count. Per-particle values that are the same
// double whoever computes them (the pressure factors) may be computed in
// shares and copied (share_of, share_values). Without MPI (or outside
// mpirun) there is one rank and every call here is a no-op.
#pragma once

#include "revsph/exact_sum.hpp"
#include "revsph/failure.hpp"
#include "revsph/lattice.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

namespace revsph::ranks {

// Joins the MPI job when the process was started by mpirun (its
// environment says so); otherwise the program runs as one rank. Both
// calls are idempotent; finish is also registered to run at exit.
void start(int* argc, char*** argv);
void finish();
// Stops every rank with this exit code (after an error only some ranks saw).
[[noreturn]] void abort(int code);

int rank();
int count();
inline bool distributed() { return count() > 1; }
inline bool root() { return rank() == 0; }
// Whether this build can run as several ranks.
bool built_with_mpi();

// Element-wise sums over the ranks, in place. A sum that leaves the
// 64-bit (128-bit) range is not wrapped: it comes back as the smallest
// value of the type, which the callers report as an overflow (a true sum
// of exactly that value is reported too).
void sum(std::int64_t* values, std::size_t count);
void sum(int128* values, std::size_t count);
template <class Integer>
constexpr Integer overflowed() {
  return static_cast<Integer>(static_cast<std::make_unsigned_t<Integer>>(1) << (8 * sizeof(Integer) - 1));
}

// An order-independent sum of doubles over the ranks (exact_sum.hpp): every
// rank ends with the total of all partial sums, the same bits for any split.
void sum(ExactSum& partial);

// Whether any rank says yes.
bool any(bool value);
// The largest value of a double over the ranks (diagnostics).
double largest(double value);
// Every rank's value, in rank order.
std::vector<std::int64_t> gather_all(std::int64_t value);
// The concatenation of every rank's bytes, in rank order, into `all`
// (resized; its capacity is kept, so repeated gathers do not allocate).
void gather_all_bytes(const void* data, std::size_t bytes, std::vector<std::byte>& all);
// One message to rank 0, and on rank 0 the next message from rank `from`
// (into `piece`, resized; its capacity is kept): for a stream of pieces
// that rank 0 takes rank by rank, so neither end holds it all at once.
void send_to_root(const void* data, std::size_t bytes);
void receive_from(int from, std::vector<std::byte>& piece);
// Rank 0's `bytes` bytes at `data` copied to every rank's `data`.
void broadcast_from_root(void* data, std::size_t bytes);
// The double sum of every rank's `values` taken one after another, rank 0's
// first: the sum one process holding them all in that order computes, the
// same bits on every rank (rank by rank, so for setup steps, not the loop).
double sum_in_rank_order(const double* values, std::size_t count);

// A per-particle loop split between the ranks: this rank's slots
// [first, end) of `count`, the ranks' shares in rank order.
struct Share {
  std::size_t first = 0, end = 0;
};
Share share_of(std::size_t count);
// After every rank has computed values[a] for the slots of its share_of,
// every rank holds all of them (the same doubles, copied, not combined).
void share_values(double* values, std::size_t count);

// The failure every rank reports: the smallest particle id any rank
// recorded, with the cause of the lowest rank that recorded it.
void agree_on_failure(FailureSlot& failure);

// Sends `bytes` bytes to rank `to` and receives what rank `from` sends
// into `received` (resized; its capacity is kept), at once, so two ranks
// may each send to the other. A partner of -1 means none: nothing is sent
// (received) and `received` comes back empty.
void send_receive(int to, const void* data, std::size_t bytes, int from, std::vector<std::byte>& received);
// The same when the receiver knows the size: `expected` bytes into
// `destination` (a message of another size is an internal error).
void send_receive_known(int to, const void* data, std::size_t bytes, int from, void* destination, std::size_t expected);

// Whether each rank holds its own particles only (slabs.hpp), so that a
// failure one rank records must be agreed before any rank raises it
// (FailureSlot::raise_if_failed asks). Set by the stepper.
void set_state_split(bool split);
bool state_split();

// Seconds this rank spent in the calls above (communication and waiting).
double communication_seconds();

} // namespace revsph::ranks
