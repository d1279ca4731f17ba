#include "revsph/ranks.hpp"

#include <algorithm>
#include <cstdlib>
#include <stdexcept>
#include <type_traits>
#include <cstring>

#ifdef REVSPH_WITH_MPI
#include <mpi.h>
#endif

namespace revsph::ranks {

namespace {

int this_rank = 0;
int rank_count = 1;
double seconds_communicating = 0.0;
bool split = false;

#ifdef REVSPH_WITH_MPI
bool joined = false;
MPI_Datatype int128_type = MPI_DATATYPE_NULL;
MPI_Op checked_sum_int64 = MPI_OP_NULL;
MPI_Op checked_sum_int128 = MPI_OP_NULL;

// Sums that saturate at the type's smallest value on overflow. A true sum
// of exactly that value is reported as an overflow too: one value of 2^64
// (2^128), whose negation, a flipped momentum, would overflow anyway.
template <class Integer>
void checked_sum(void* in, void* inout, int* length, MPI_Datatype*) {
  const Integer poison = overflowed<Integer>();
  for (int i = 0; i < *length; ++i) {
    Integer a, b;
    std::memcpy(&a, static_cast<const char*>(in) + i * sizeof(Integer), sizeof(Integer));
    std::memcpy(&b, static_cast<char*>(inout) + i * sizeof(Integer), sizeof(Integer));
    Integer result;
    if (a == poison || b == poison || __builtin_add_overflow(a, b, &result)) result = poison;
    std::memcpy(static_cast<char*>(inout) + i * sizeof(Integer), &result, sizeof(Integer));
  }
}

// Times one collective call.
template <class Call>
void timed(Call&& call) {
  const double started = MPI_Wtime();
  call();
  seconds_communicating += MPI_Wtime() - started;
}

// Large arrays go in pieces whose element counts fit an int.
template <class Element, class Reduce>
void in_pieces(Element* values, std::size_t count, Reduce&& reduce) {
  constexpr std::size_t piece = std::size_t(1) << 28;
  for (std::size_t first = 0; first < count; first += piece) {
    reduce(values + first, static_cast<int>(std::min(piece, count - first)));
  }
}

// The counts and offsets of an Allgatherv in which rank r gives sizes[r]
// elements, placed in rank order; false when the total does not fit MPI's
// int counts. Kept between calls by the callers: no allocation once grown.
bool gather_layout(const std::vector<std::int64_t>& sizes, std::vector<int>& counts, std::vector<int>& offsets) {
  counts.resize(sizes.size());
  offsets.resize(sizes.size());
  std::int64_t total = 0;
  for (std::size_t r = 0; r < sizes.size(); ++r) {
    if (total + sizes[r] > INT32_MAX) return false;
    offsets[r] = static_cast<int>(total);
    counts[r] = static_cast<int>(sizes[r]);
    total += sizes[r];
  }
  return true;
}

// The next message from `from` with `tag`, of the size it arrives with.
void receive_message(int from, int tag, std::vector<std::byte>& into) {
  MPI_Status status;
  MPI_Probe(from, tag, MPI_COMM_WORLD, &status);
  int incoming = 0;
  MPI_Get_count(&status, MPI_BYTE, &incoming);
  into.resize(static_cast<std::size_t>(incoming));
  MPI_Recv(into.data(), incoming, MPI_BYTE, from, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
}

bool launched_by_mpirun() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMIX_RANK") || std::getenv("PMI_SIZE");
}
#endif

} // namespace

bool built_with_mpi() {
#ifdef REVSPH_WITH_MPI
  return true;
#else
  return false;
#endif
}

void start(int* argc, char*** argv) {
#ifdef REVSPH_WITH_MPI
  if (joined || !launched_by_mpirun()) return;
  int provided = 0;
  // Only the main thread calls MPI (OpenMP threads never do).
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
  joined = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &this_rank);
  MPI_Comm_size(MPI_COMM_WORLD, &rank_count);
  MPI_Type_contiguous(16, MPI_BYTE, &int128_type);
  MPI_Type_commit(&int128_type);
  MPI_Op_create(&checked_sum<std::int64_t>, 1, &checked_sum_int64);
  MPI_Op_create(&checked_sum<int128>, 1, &checked_sum_int128);
  std::atexit(finish);
#else
  (void)argc;
  (void)argv;
#endif
}

void finish() {
#ifdef REVSPH_WITH_MPI
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!joined || finalized) return;
  MPI_Op_free(&checked_sum_int64);
  MPI_Op_free(&checked_sum_int128);
  MPI_Type_free(&int128_type);
  MPI_Finalize();
#endif
}

void abort(int code) {
#ifdef REVSPH_WITH_MPI
  if (joined && rank_count > 1) MPI_Abort(MPI_COMM_WORLD, code);
#endif
  std::exit(code);
}

int rank() { return this_rank; }
int count() { return rank_count; }

void sum(std::int64_t* values, std::size_t count) {
#ifdef REVSPH_WITH_MPI
  if (rank_count <= 1) return;
  // When no rank holds a magnitude above 2^63 / ranks, no partial sum can
  // overflow and MPI's own (faster) sum is exact; otherwise the checked one.
  std::uint64_t largest = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint64_t magnitude = values[i] < 0 ? 0 - static_cast<std::uint64_t>(values[i]) : static_cast<std::uint64_t>(values[i]);
    largest = std::max(largest, magnitude);
  }
  timed([&] {
    std::uint64_t largest_anywhere = 0;
    MPI_Allreduce(&largest, &largest_anywhere, 1, MPI_UINT64_T, MPI_MAX, MPI_COMM_WORLD);
    const bool bounded = largest_anywhere < (std::uint64_t(1) << 63) / static_cast<std::uint64_t>(rank_count);
    in_pieces(values, count, [&](std::int64_t* first, int n) {
      MPI_Allreduce(MPI_IN_PLACE, first, n, MPI_INT64_T, bounded ? MPI_SUM : checked_sum_int64, MPI_COMM_WORLD);
    });
  });
#else
  (void)values;
  (void)count;
#endif
}

void sum(int128* values, std::size_t count) {
#ifdef REVSPH_WITH_MPI
  if (rank_count <= 1) return;
  timed([&] {
    in_pieces(values, count, [](int128* first, int n) {
      MPI_Allreduce(MPI_IN_PLACE, first, n, int128_type, checked_sum_int128, MPI_COMM_WORLD);
    });
  });
#else
  (void)values;
  (void)count;
#endif
}

void sum(ExactSum& partial) {
  if (rank_count <= 1) return;
  auto& bins = partial.carried_bins();
  sum(bins.data(), bins.size());
  if (any(partial.has_nonfinite())) partial.add_nonfinite();
}

bool any(bool value) {
#ifdef REVSPH_WITH_MPI
  if (rank_count <= 1) return value;
  int local = value ? 1 : 0, result = 0;
  timed([&] { MPI_Allreduce(&local, &result, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD); });
  return result != 0;
#else
  return value;
#endif
}

double largest(double value) {
#ifdef REVSPH_WITH_MPI
  if (rank_count <= 1) return value;
  double result = value;
  timed([&] { MPI_Allreduce(&value, &result, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD); });
  return result;
#else
  return value;
#endif
}

std::vector<std::int64_t> gather_all(std::int64_t value) {
  std::vector<std::int64_t> values(static_cast<std::size_t>(rank_count), value);
#ifdef REVSPH_WITH_MPI
  if (rank_count > 1) {
    timed([&] { MPI_Allgather(&value, 1, MPI_INT64_T, values.data(), 1, MPI_INT64_T, MPI_COMM_WORLD); });
  }
#endif
  return values;
}

void gather_all_bytes(const void* data, std::size_t bytes, std::vector<std::byte>& all) {
#ifdef REVSPH_WITH_MPI
  if (rank_count > 1) {
    // Kept between calls: a gather allocates only when the total grows.
    static std::vector<std::int64_t> sizes;
    static std::vector<int> counts, offsets;
    sizes.assign(static_cast<std::size_t>(rank_count), static_cast<std::int64_t>(bytes));
    timed([&] { MPI_Allgather(MPI_IN_PLACE, 0, MPI_DATATYPE_NULL, sizes.data(), 1, MPI_INT64_T, MPI_COMM_WORLD); });
    if (!gather_layout(sizes, counts, offsets)) throw std::runtime_error("rank exchange: more than 2 GiB of pairs in one gather");
    all.resize(static_cast<std::size_t>(offsets.back()) + static_cast<std::size_t>(counts.back()));
    timed([&] {
      MPI_Allgatherv(data, static_cast<int>(bytes), MPI_BYTE, all.data(), counts.data(), offsets.data(), MPI_BYTE,
                     MPI_COMM_WORLD);
    });
    return;
  }
#endif
  all.resize(bytes);
  if (bytes > 0) std::memcpy(all.data(), data, bytes);
}

void send_to_root(const void* data, std::size_t bytes) {
#ifdef REVSPH_WITH_MPI
  if (rank_count <= 1) return;
  if (bytes > static_cast<std::size_t>(INT32_MAX)) throw std::logic_error("rank exchange: a piece of more than 2 GiB");
  timed([&] { MPI_Send(data, static_cast<int>(bytes), MPI_BYTE, 0, 7, MPI_COMM_WORLD); });
#else
  (void)data;
  (void)bytes;
#endif
}

void receive_from(int from, std::vector<std::byte>& piece) {
  piece.clear();
#ifdef REVSPH_WITH_MPI
  if (rank_count <= 1) return;
  timed([&] { receive_message(from, 7, piece); });
#else
  (void)from;
#endif
}

void broadcast_from_root(void* data, std::size_t bytes) {
#ifdef REVSPH_WITH_MPI
  if (rank_count > 1) {
    if (bytes > static_cast<std::size_t>(INT32_MAX)) throw std::logic_error("rank exchange: a broadcast of more than 2 GiB");
    timed([&] { MPI_Bcast(data, static_cast<int>(bytes), MPI_BYTE, 0, MPI_COMM_WORLD); });
  }
#else
  (void)data;
  (void)bytes;
#endif
}

double sum_in_rank_order(const double* values, std::size_t count) {
  double sum = 0.0;
#ifdef REVSPH_WITH_MPI
  constexpr int tag = 8;
  if (rank_count > 1 && this_rank > 0) {
    timed([&] { MPI_Recv(&sum, 1, MPI_DOUBLE, this_rank - 1, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE); });
  }
#endif
  for (std::size_t i = 0; i < count; ++i) sum += values[i];
#ifdef REVSPH_WITH_MPI
  if (rank_count > 1) {
    timed([&] {
      if (this_rank + 1 < rank_count) MPI_Send(&sum, 1, MPI_DOUBLE, this_rank + 1, tag, MPI_COMM_WORLD);
      MPI_Bcast(&sum, 1, MPI_DOUBLE, rank_count - 1, MPI_COMM_WORLD);
    });
  }
#endif
  return sum;
}

namespace {
// Shares fit MPI's int counts, or the loop is not split.
bool splittable(std::size_t count) { return rank_count > 1 && count <= static_cast<std::size_t>(INT32_MAX); }
std::size_t share_boundary(std::size_t count, int rank) {
  return static_cast<std::size_t>(static_cast<unsigned __int128>(count) * static_cast<unsigned>(rank) /
                                  static_cast<unsigned>(rank_count));
}
} // namespace

Share share_of(std::size_t count) {
  if (!splittable(count)) return {0, count};
  return {share_boundary(count, this_rank), share_boundary(count, this_rank + 1)};
}

void share_values(double* values, std::size_t count) {
#ifdef REVSPH_WITH_MPI
  if (!splittable(count)) return;
  // Kept between calls: the step allocates nothing here. The shares are
  // consecutive, so the layout's offsets are the share boundaries.
  static std::vector<std::int64_t> sizes;
  static std::vector<int> counts, offsets;
  sizes.resize(static_cast<std::size_t>(rank_count));
  for (int r = 0; r < rank_count; ++r) {
    sizes[static_cast<std::size_t>(r)] = static_cast<std::int64_t>(share_boundary(count, r + 1) - share_boundary(count, r));
  }
  gather_layout(sizes, counts, offsets); // fits: splittable(count)
  timed([&] {
    MPI_Allgatherv(MPI_IN_PLACE, 0, MPI_DATATYPE_NULL, values, counts.data(), offsets.data(), MPI_DOUBLE, MPI_COMM_WORLD);
  });
#else
  (void)values;
  (void)count;
#endif
}

void agree_on_failure(FailureSlot& failure) {
#ifdef REVSPH_WITH_MPI
  if (rank_count <= 1) return;
  const std::int64_t mine = failure.failed ? failure.particle_id : INT64_MAX;
  std::int64_t smallest = mine;
  timed([&] { MPI_Allreduce(&mine, &smallest, 1, MPI_INT64_T, MPI_MIN, MPI_COMM_WORLD); });
  if (smallest == INT64_MAX) return;
  const int candidate = mine == smallest ? this_rank : rank_count;
  int teller = rank_count;
  char cause[256] = {};
  timed([&] {
    MPI_Allreduce(&candidate, &teller, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    if (this_rank == teller) std::strncpy(cause, failure.cause.c_str(), sizeof cause - 1);
    MPI_Bcast(cause, sizeof cause, MPI_CHAR, teller, MPI_COMM_WORLD);
  });
  failure.failed = true;
  failure.particle_id = smallest;
  failure.cause = cause;
#else
  (void)failure;
#endif
}

void send_receive(int to, const void* data, std::size_t bytes, int from, std::vector<std::byte>& received) {
  received.clear();
#ifdef REVSPH_WITH_MPI
  if (rank_count <= 1) return;
  if (bytes > static_cast<std::size_t>(INT32_MAX)) throw std::runtime_error("rank exchange: more than 2 GiB to one rank");
  // One message each way: the size is read from the arriving message.
  timed([&] {
    MPI_Request sending = MPI_REQUEST_NULL;
    if (to >= 0) MPI_Isend(data, static_cast<int>(bytes), MPI_BYTE, to, 3, MPI_COMM_WORLD, &sending);
    if (from >= 0) receive_message(from, 3, received);
    MPI_Wait(&sending, MPI_STATUS_IGNORE);
  });
#else
  (void)to;
  (void)data;
  (void)bytes;
  (void)from;
#endif
}

void send_receive_known(int to, const void* data, std::size_t bytes, int from, void* destination, std::size_t expected) {
#ifdef REVSPH_WITH_MPI
  if (rank_count <= 1) return;
  if (bytes > static_cast<std::size_t>(INT32_MAX) || expected > static_cast<std::size_t>(INT32_MAX)) {
    throw std::runtime_error("rank exchange: more than 2 GiB to one rank");
  }
  int arrived = 0;
  timed([&] {
    MPI_Status status;
    MPI_Sendrecv(data, to >= 0 ? static_cast<int>(bytes) : 0, MPI_BYTE, to >= 0 ? to : MPI_PROC_NULL, 4, destination,
                 from >= 0 ? static_cast<int>(expected) : 0, MPI_BYTE, from >= 0 ? from : MPI_PROC_NULL, 4, MPI_COMM_WORLD,
                 &status);
    if (from >= 0) MPI_Get_count(&status, MPI_BYTE, &arrived);
  });
  if (from >= 0 && static_cast<std::size_t>(arrived) != expected) {
    throw std::logic_error("rank exchange: a halo message has another size than its layer");
  }
#else
  (void)to;
  (void)data;
  (void)bytes;
  (void)from;
  (void)destination;
  (void)expected;
#endif
}

void set_state_split(bool value) { split = value; }
bool state_split() { return split && rank_count > 1; }

double communication_seconds() { return seconds_communicating; }

} // namespace revsph::ranks
