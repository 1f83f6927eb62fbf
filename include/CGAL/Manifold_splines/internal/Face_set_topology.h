// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_INTERNAL_FACE_SET_TOPOLOGY_H
#define CGAL_MANIFOLD_SPLINES_INTERNAL_FACE_SET_TOPOLOGY_H

// Exact (integer) topology of a set of faces of an Indexed_mesh: the disk test of the user manual
// (connected, every vertex link a single path or cycle, χ = 1, one boundary loop) and the
// ordered boundary loop. Stamps instead of hash sets keep repeated tests (one per chart and per
// chart pair) cheap.

#include <CGAL/Manifold_splines/internal/Indexed_mesh.h>

#include <vector>

namespace CGAL {
namespace Manifold_splines {
namespace internal {

enum class Face_set_defect
{
  NONE = 0,
  EMPTY,
  DISCONNECTED,
  NON_MANIFOLD_VERTEX, // a vertex whose faces in the set form several fans
  EULER_CHARACTERISTIC,
  BOUNDARY_LOOPS       // not exactly one boundary loop
};

inline const char* face_set_defect_name(Face_set_defect d)
{
  switch(d)
  {
    case Face_set_defect::NONE: return "none";
    case Face_set_defect::EMPTY: return "empty";
    case Face_set_defect::DISCONNECTED: return "disconnected";
    case Face_set_defect::NON_MANIFOLD_VERTEX: return "non-manifold vertex";
    case Face_set_defect::EULER_CHARACTERISTIC: return "Euler characteristic != 1";
    default: return "not exactly one boundary loop";
  }
}

class Face_set_topology
{
public:
  explicit Face_set_topology(const Indexed_mesh& m)
    : m_(&m), fstamp_(m.nf, 0), fseen_(m.nf, 0), vstamp_(m.nv, 0), hstamp_(2 * std::size_t(m.ne), 0)
  {}

  /// Disk test of `faces` (no duplicates). When `loop` is given and the set is a disk, it receives
  /// the boundary halfedges (halfedges of the set's faces) in ccw order around the set.
  Face_set_defect disk_test(const std::vector<int>& faces, std::vector<int>* loop = nullptr)
  {
    if(faces.empty()) return Face_set_defect::EMPTY;
    const Indexed_mesh& m = *m_;
    const unsigned s = next_stamp();
    for(int f : faces) fstamp_[f] = s;
    verts_.clear();
    long B = 0;
    for(int f : faces)
      for(int k = 0; k < 3; ++k)
      {
        const int v = m.face_vertex(f, k);
        if(vstamp_[v] != s) { vstamp_[v] = s; verts_.push_back(v); }
        if(!in(m.face(m.face_he[f][k] ^ 1), s)) ++B;
      }
    const long F = long(faces.size()), V = long(verts_.size()), E = (3 * F + B) / 2;
    // connected through edges
    queue_.assign(1, faces[0]);
    fseen_[faces[0]] = s;
    for(std::size_t i = 0; i < queue_.size(); ++i)
      for(int k = 0; k < 3; ++k)
      {
        const int g = m.face(m.face_he[queue_[i]][k] ^ 1);
        if(in(g, s) && fseen_[g] != s) { fseen_[g] = s; queue_.push_back(g); }
      }
    if(long(queue_.size()) != F) return Face_set_defect::DISCONNECTED;
    // every vertex: the set's faces around it form one fan
    for(int v : verts_)
    {
      const int g0 = m.vertex_out[v];
      flags_.clear();
      int g = g0;
      do { flags_.push_back(in(m.face(g), s)); g = m.rotate_cw(g); } while(g != g0);
      int runs = 0, inside = 0;
      const int total = int(flags_.size());
      for(int i = 0; i < total; ++i)
      {
        inside += flags_[i];
        if(flags_[i] && !flags_[(i + total - 1) % total]) ++runs;
      }
      if(inside == total) runs = 1; // full cycle around an interior vertex
      if(runs != 1) return Face_set_defect::NON_MANIFOLD_VERTEX;
    }
    if(V - E + F != 1) return Face_set_defect::EULER_CHARACTERISTIC;
    // boundary loops
    int loops = 0;
    for(int f : faces)
      for(int k = 0; k < 3; ++k)
      {
        const int h = m.face_he[f][k];
        if(in(m.face(h ^ 1), s) || hstamp_[h] == s) continue;
        ++loops;
        if(loops > 1) return Face_set_defect::BOUNDARY_LOOPS;
        if(loop) loop->clear();
        int c = h;
        do
        {
          hstamp_[c] = s;
          if(loop) loop->push_back(c);
          c = next_boundary(c, s);
        } while(c != h);
      }
    if(loops != 1) return Face_set_defect::BOUNDARY_LOOPS;
    return Face_set_defect::NONE;
  }

  /// vertices of the last tested set
  const std::vector<int>& last_vertices() const { return verts_; }

private:
  unsigned next_stamp()
  {
    if(++stamp_ == 0)
    {
      std::fill(fstamp_.begin(), fstamp_.end(), 0u);
      std::fill(fseen_.begin(), fseen_.end(), 0u);
      std::fill(vstamp_.begin(), vstamp_.end(), 0u);
      std::fill(hstamp_.begin(), hstamp_.end(), 0u);
      stamp_ = 1;
    }
    return stamp_;
  }
  bool in(int f, unsigned s) const { return f >= 0 && fstamp_[f] == s; }
  // next boundary halfedge of the set after h (h's face in the set, its opposite not): turn around target(h)
  int next_boundary(int h, unsigned s) const
  {
    int g = m_->next(h);
    while(in(m_->face(g ^ 1), s)) g = m_->next(g ^ 1);
    return g;
  }

  const Indexed_mesh* m_;
  std::vector<unsigned> fstamp_, fseen_, vstamp_, hstamp_;
  unsigned stamp_ = 0;
  std::vector<int> verts_, queue_;
  std::vector<char> flags_;
};

} // namespace internal
} // namespace Manifold_splines
} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_INTERNAL_FACE_SET_TOPOLOGY_H
