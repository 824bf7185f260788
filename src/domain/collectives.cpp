#include "mpsph/domain/collectives.hpp"

#include <mpi.h>

#include <algorithm>
#include <climits>
#include <cstring>
#include <string>

#include "mpsph/core/error.hpp"

namespace mpsph::domain {

namespace {

// One tag for every piece: MPI keeps messages between two ranks on one tag
// in order, so the pieces of a block arrive in the order they were posted.
constexpr int kPieceTag = 0x6d70;

int as_int(std::uint64_t n) { return int(n); }  // only after fits_native

void post_pieces(const std::byte* base, std::uint64_t n, int peer, bool send, const Comm& comm, std::uint64_t limit,
                 std::vector<MPI_Request>& req) {
  for (const Piece& p : pieces_of(n, std::min<std::uint64_t>(limit, std::uint64_t(INT_MAX)))) {
    req.emplace_back();
    if (send)
      MPI_Isend(base + p.begin, as_int(p.size), MPI_BYTE, peer, kPieceTag, comm.raw(), &req.back());
    else
      MPI_Irecv(const_cast<std::byte*>(base) + p.begin, as_int(p.size), MPI_BYTE, peer, kPieceTag, comm.raw(),
                &req.back());
  }
}

std::vector<int> ints(const std::vector<std::uint64_t>& v) { return {v.begin(), v.end()}; }

}  // namespace

Blocks blocks_of(std::span<const std::uint64_t> count) {
  Blocks b;
  b.count.assign(count.begin(), count.end());
  b.offset.resize(count.size());
  for (std::size_t r = 0; r < count.size(); ++r) {
    b.offset[r] = b.total;
    if (count[r] > UINT64_MAX - b.total) throw Error("message layout: the total exceeds 2^64 bytes");
    b.total += count[r];
  }
  return b;
}

bool fits_native(const Blocks& b, std::uint64_t limit) {
  return b.total <= std::min<std::uint64_t>(limit, std::uint64_t(INT_MAX));
}

std::vector<Piece> pieces_of(std::uint64_t n, std::uint64_t limit) {
  if (limit == 0) throw Error("message pieces: the limit must be positive");
  std::vector<Piece> out;
  out.reserve(std::size_t(n / limit + 1));
  for (std::uint64_t b = 0; b < n; b += std::min(limit, n - b)) out.push_back({b, std::min(limit, n - b)});
  return out;
}

std::vector<std::byte> gather_bytes(std::span<const std::byte> mine, const Comm& comm, bool all_ranks,
                                    Blocks* layout, std::uint64_t limit) {
  const int P = comm.size(), me = comm.rank();
  std::vector<std::uint64_t> count(std::size_t(P), 0);
  const std::uint64_t n = mine.size();
  if (P == 1) count[0] = n;
  else MPI_Allgather(&n, 1, MPI_UINT64_T, count.data(), 1, MPI_UINT64_T, comm.raw());
  const Blocks b = blocks_of(count);
  const bool receive = all_ranks || comm.root();
  std::vector<std::byte> out(receive ? std::size_t(b.total) : 0);
  if (P == 1) {
    if (n) std::memcpy(out.data(), mine.data(), n);
  } else if (fits_native(b, limit)) {
    const auto c = ints(b.count), d = ints(b.offset);
    if (all_ranks)
      MPI_Allgatherv(mine.data(), as_int(n), MPI_BYTE, out.data(), c.data(), d.data(), MPI_BYTE, comm.raw());
    else
      MPI_Gatherv(mine.data(), as_int(n), MPI_BYTE, out.data(), c.data(), d.data(), MPI_BYTE, 0, comm.raw());
  } else {
    std::vector<MPI_Request> req;
    for (int r = 0; r < P; ++r) {
      if (r == me) continue;
      const std::size_t ur = std::size_t(r);
      if (receive) post_pieces(out.data() + b.offset[ur], b.count[ur], r, false, comm, limit, req);
      if (all_ranks || r == 0) post_pieces(mine.data(), n, r, true, comm, limit, req);
    }
    if (receive && n) std::memcpy(out.data() + b.offset[std::size_t(me)], mine.data(), n);
    MPI_Waitall(int(req.size()), req.data(), MPI_STATUSES_IGNORE);
  }
  if (layout) *layout = b;
  return out;
}

std::vector<std::byte> exchange_bytes(std::span<const std::byte> send, std::span<const std::uint64_t> send_count,
                                      const Comm& comm, Blocks* received, std::uint64_t limit) {
  const int P = comm.size(), me = comm.rank();
  const std::size_t nP = std::size_t(P);
  if (send_count.size() != nP) throw Error("exchange_bytes: one count per rank is needed");
  const Blocks s = blocks_of(send_count);
  if (s.total != send.size()) throw Error("exchange_bytes: the counts do not add up to the buffer");
  std::vector<std::uint64_t> rcount(nP, 0);
  if (P == 1) rcount[0] = s.count[0];
  else MPI_Alltoall(s.count.data(), 1, MPI_UINT64_T, rcount.data(), 1, MPI_UINT64_T, comm.raw());
  const Blocks r = blocks_of(rcount);
  std::vector<std::byte> out(std::size_t(r.total));
  // Every rank must take the same path: agree on the largest buffer.
  const std::uint64_t biggest = comm.max(std::max(s.total, r.total));
  if (P == 1) {
    if (s.total) std::memcpy(out.data(), send.data(), s.total);
  } else if (biggest <= std::min<std::uint64_t>(limit, std::uint64_t(INT_MAX))) {
    const auto sc = ints(s.count), sd = ints(s.offset), rc = ints(r.count), rd = ints(r.offset);
    MPI_Alltoallv(send.data(), sc.data(), sd.data(), MPI_BYTE, out.data(), rc.data(), rd.data(), MPI_BYTE,
                  comm.raw());
  } else {
    std::vector<MPI_Request> req;
    for (int q = 0; q < P; ++q) {
      if (q == me) continue;
      const std::size_t uq = std::size_t(q);
      post_pieces(out.data() + r.offset[uq], r.count[uq], q, false, comm, limit, req);
      post_pieces(send.data() + s.offset[uq], s.count[uq], q, true, comm, limit, req);
    }
    const std::size_t um = std::size_t(me);
    if (s.count[um]) std::memcpy(out.data() + r.offset[um], send.data() + s.offset[um], s.count[um]);
    MPI_Waitall(int(req.size()), req.data(), MPI_STATUSES_IGNORE);
  }
  if (received) *received = r;
  return out;
}

}  // namespace mpsph::domain
