// CGAL cross-check of liberd's constrained Delaunay triangulation.
//
// For every generated case (a W x H domain and a script of operations:
// points inserted one by one with various hints or in bulk, constraints
// between earlier points, interleaved) this program
//  1. runs the script on liberd through its public API only, checking each
//     status, duplicate ids, locate results and erd_cdt_validate;
//  2. replays the script on CGAL's Constrained_Delaunay_triangulation_2
//     (EPICK, default intersection tag) to decide which constraints CGAL
//     refuses (Intersection_of_constraints_exception); liberd must refuse
//     exactly those with ERD_E_CROSSING;
//  3. builds a fresh CGAL CDT of the final points (inserted with hints) and
//     the accepted constraints (inserted by vertex handle) and requires the
//     identical set of triangles and of constrained sub-edges.
//
// Triangles are compared as coordinate triples rotated so that the smallest
// (x, y) vertex comes first. liberd's triangles have
// orient = (b.x-a.x)(c.y-a.y) - (b.y-a.y)(c.x-a.x) > 0, which is exactly
// CGAL's counter-clockwise test, so both are compared without reflection;
// the harness checks orient > 0 on both sides so a convention slip shows up
// as its own failure rather than as a mismatch.
//
// A failing case is shrunk (operations, then bulk points, dropped while the
// same kind of failure persists) and printed as a text case that
// `cgal_xcheck --case FILE` runs again. Usage: cgal_xcheck --help.

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include "erd.h"
#include "erd/cdt.h"

namespace {

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef CGAL::Constrained_Delaunay_triangulation_2<K> Cgal_cdt;
typedef Cgal_cdt::Point Cgal_point;
typedef Cgal_cdt::Vertex_handle Cgal_vertex;
typedef Cgal_cdt::Face_handle Cgal_face;

// ------------------------------------------------------------------ random

struct Rng {
    uint64_t s;
    explicit Rng(uint64_t seed) : s(seed) {}
    uint64_t next()  // SplitMix64
    {
        uint64_t z = (s += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    uint32_t below(uint32_t n) { return n == 0 ? 0 : (uint32_t)(next() % n); }
    int32_t range(int32_t lo, int32_t hi) { return lo + (int32_t)below((uint32_t)(hi - lo + 1)); }
    double unit() { return (double)(next() >> 11) * (1.0 / 9007199254740992.0); }
    bool chance(double p) { return unit() < p; }
};

// ------------------------------------------------------------------- cases

struct Pt {
    int32_t x, y;
    bool operator<(const Pt &o) const { return x != o.x ? x < o.x : y < o.y; }
    bool operator==(const Pt &o) const { return x == o.x && y == o.y; }
};

enum Op_kind {
    OP_POINT,        // insert one point, no hint
    OP_POINT_PREV,   // hint: a triangle incident to the previously inserted vertex
                     // (erd_cdt_vertex_triangle or erd_cdt_vertex_star, alternately)
    OP_POINT_LOCATE, // hint: erd_cdt_locate(x, y) of this very point
    OP_POINT_FAR,    // hint: triangle (k mod triangle_count), usually far away
    OP_BULK,         // erd_cdt_insert_points on a list
    OP_CONSTRAINT    // constraint between point numbers a and b
};

struct Op {
    Op_kind kind;
    std::vector<Pt> pts;  // one point, or the bulk list
    uint32_t a, b;        // constraint: point numbers (order of appearance)
    uint32_t k;           // OP_POINT_FAR: hint seed
};

struct Case {
    std::string name;
    std::string category;
    uint32_t w, h;
    std::vector<Op> ops;
};

static size_t case_point_count(const Case &c)
{
    size_t n = 0;
    for (const Op &op : c.ops)
        n += op.pts.size();
    return n;
}

static std::string case_text(const Case &c)
{
    std::ostringstream o;
    o << "# " << c.name << "\n";
    o << "# points are numbered 0.. in order of appearance (bulk points included);\n"
         "# the four corners are implicit\n";
    o << "domain " << c.w << " " << c.h << "\n";
    for (const Op &op : c.ops) {
        switch (op.kind) {
        case OP_POINT: o << "point " << op.pts[0].x << " " << op.pts[0].y << "\n"; break;
        case OP_POINT_PREV: o << "point-hint-prev " << op.pts[0].x << " " << op.pts[0].y << "\n"; break;
        case OP_POINT_LOCATE: o << "point-hint-locate " << op.pts[0].x << " " << op.pts[0].y << "\n"; break;
        case OP_POINT_FAR:
            o << "point-hint-far " << op.pts[0].x << " " << op.pts[0].y << " " << op.k << "\n";
            break;
        case OP_BULK:
            o << "bulk " << op.pts.size() << "\n";
            for (const Pt &p : op.pts)
                o << "  " << p.x << " " << p.y << "\n";
            break;
        case OP_CONSTRAINT: o << "constraint " << op.a << " " << op.b << "\n"; break;
        }
    }
    return o.str();
}

static bool parse_case(std::istream &in, Case &c, std::string &err)
{
    c = Case();
    c.name = "file";
    std::string word;
    bool have_domain = false;
    uint32_t npts = 0;
    while (in >> word) {
        if (word[0] == '#') {
            std::string rest;
            std::getline(in, rest);
            continue;
        }
        Op op;
        op.a = op.b = op.k = 0;
        Pt p = {0, 0};
        if (word == "domain") {
            if (!(in >> c.w >> c.h)) { err = "bad domain line"; return false; }
            have_domain = true;
            continue;
        } else if (word == "point" || word == "point-hint-prev" || word == "point-hint-locate" ||
                   word == "point-hint-far") {
            if (!(in >> p.x >> p.y)) { err = "bad point line"; return false; }
            op.kind = word == "point" ? OP_POINT
                    : word == "point-hint-prev" ? OP_POINT_PREV
                    : word == "point-hint-locate" ? OP_POINT_LOCATE : OP_POINT_FAR;
            if (op.kind == OP_POINT_FAR && !(in >> op.k)) { err = "bad point-hint-far line"; return false; }
            op.pts.push_back(p);
        } else if (word == "bulk") {
            size_t n;
            if (!(in >> n) || n > 100000000) { err = "bad bulk line"; return false; }
            op.kind = OP_BULK;
            for (size_t i = 0; i < n; i++) {
                if (!(in >> p.x >> p.y)) { err = "bad bulk point"; return false; }
                op.pts.push_back(p);
            }
        } else if (word == "constraint") {
            op.kind = OP_CONSTRAINT;
            if (!(in >> op.a >> op.b)) { err = "bad constraint line"; return false; }
            if (op.a >= npts || op.b >= npts) {
                err = "constraint refers to a point not yet inserted";
                return false;
            }
        } else {
            err = "unknown word '" + word + "'";
            return false;
        }
        npts += (uint32_t)op.pts.size();
        c.ops.push_back(op);
    }
    if (!have_domain) { err = "no domain line"; return false; }
    if (c.w < 2 || c.h < 2 || c.w > 65535 || c.h > 65535) { err = "domain must be 2..65535 each"; return false; }
    for (const Op &op : c.ops)
        for (const Pt &q : op.pts)
            if (q.x < 0 || q.y < 0 || (uint32_t)q.x >= c.w || (uint32_t)q.y >= c.h) {
                err = "point outside the domain";
                return false;
            }
    return true;
}

// --------------------------------------------------------------- geometry

static int64_t orient(Pt a, Pt b, Pt c)
{
    return (int64_t)(b.x - a.x) * (c.y - a.y) - (int64_t)(b.y - a.y) * (c.x - a.x);
}

static int sgn(int64_t v) { return (v > 0) - (v < 0); }

// Proper crossing: the open segments meet in exactly one point interior to both.
static bool proper_cross(Pt p, Pt q, Pt r, Pt s)
{
    int o1 = sgn(orient(p, q, r)), o2 = sgn(orient(p, q, s));
    int o3 = sgn(orient(r, s, p)), o4 = sgn(orient(r, s, q));
    return o1 * o2 < 0 && o3 * o4 < 0;
}

typedef std::array<int32_t, 6> Tri;     // canonical: smallest (x,y) first, CCW
typedef std::array<int32_t, 4> Seg;     // (min point, max point)

static Tri canon_tri(Pt a, Pt b, Pt c)
{
    Pt v[3] = {a, b, c};
    int m = 0;
    for (int i = 1; i < 3; i++)
        if (v[i] < v[m])
            m = i;
    Tri t;
    for (int i = 0; i < 3; i++) {
        t[2 * i] = v[(m + i) % 3].x;
        t[2 * i + 1] = v[(m + i) % 3].y;
    }
    return t;
}

static Seg canon_seg(Pt a, Pt b)
{
    if (b < a)
        std::swap(a, b);
    Seg s = {{a.x, a.y, b.x, b.y}};
    return s;
}

static std::string tri_str(const Tri &t)
{
    char buf[96];
    snprintf(buf, sizeof buf, "(%d,%d) (%d,%d) (%d,%d)", t[0], t[1], t[2], t[3], t[4], t[5]);
    return buf;
}

static std::string seg_str(const Seg &s)
{
    char buf[64];
    snprintf(buf, sizeof buf, "(%d,%d)-(%d,%d)", s[0], s[1], s[2], s[3]);
    return buf;
}

// ---------------------------------------------------------------- outcome

struct Outcome {
    std::string kind;    // "" when the case passed
    std::string detail;
    bool ok() const { return kind.empty(); }
};

struct Fail {
    std::string kind, detail;
};

#define FAIL(k, msg)                                    \
    do {                                                \
        std::ostringstream fail_os_;                    \
        fail_os_ << msg;                                \
        throw Fail{(k), fail_os_.str()};                \
    } while (0)

// ---------------------------------------------------------------- liberd side

struct Liberd {
    erd_cdt *cdt = nullptr;
    ~Liberd() { erd_cdt_destroy(cdt); }
};

static std::vector<Tri> liberd_triangles(const erd_cdt *cdt, std::vector<Seg> *from_bits)
{
    uint32_t nt = erd_cdt_triangle_count(cdt);
    std::vector<Tri> out;
    out.reserve(nt);
    for (uint32_t t = 0; t < nt; t++) {
        uint32_t v[3];
        uint8_t cmask = 0;
        erd_status st = erd_cdt_triangle(cdt, t, v, nullptr, &cmask);
        if (st != ERD_OK)
            FAIL("liberd-status", "erd_cdt_triangle(" << t << ") = " << erd_status_name(st));
        Pt p[3];
        for (int i = 0; i < 3; i++) {
            st = erd_cdt_vertex(cdt, v[i], &p[i].x, &p[i].y);
            if (st != ERD_OK)
                FAIL("liberd-status", "triangle " << t << " has bad vertex id " << v[i]);
        }
        if (orient(p[0], p[1], p[2]) <= 0)
            FAIL("orientation", "liberd triangle " << t << " " << tri_str(canon_tri(p[0], p[1], p[2]))
                                                   << " has orient <= 0");
        out.push_back(canon_tri(p[0], p[1], p[2]));
        if (from_bits)
            for (int i = 0; i < 3; i++)
                if (cmask & (1u << i))
                    from_bits->push_back(canon_seg(p[i], p[(i + 1) % 3]));
    }
    std::sort(out.begin(), out.end());
    if (from_bits) {
        std::sort(from_bits->begin(), from_bits->end());
        from_bits->erase(std::unique(from_bits->begin(), from_bits->end()), from_bits->end());
    }
    return out;
}

static std::vector<Seg> liberd_constrained(const erd_cdt *cdt)
{
    uint32_t n = erd_cdt_constrained_edge_count(cdt), count = 0;
    std::vector<uint32_t> pairs(2 * (size_t)n + 2);
    erd_status st = erd_cdt_constrained_edges(cdt, pairs.data(), n, &count);
    if (st != ERD_OK || count != n)
        FAIL("liberd-status", "erd_cdt_constrained_edges: " << erd_status_name(st) << ", count " << count
                                                            << " vs constrained_edge_count " << n);
    std::vector<Seg> out;
    for (uint32_t i = 0; i < count; i++) {
        if (pairs[2 * i] >= pairs[2 * i + 1])
            FAIL("liberd-status", "constrained edge " << i << " pair not (lower, higher): "
                                                      << pairs[2 * i] << "," << pairs[2 * i + 1]);
        if (i > 0 && !(pairs[2 * i - 2] < pairs[2 * i] ||
                       (pairs[2 * i - 2] == pairs[2 * i] && pairs[2 * i - 1] < pairs[2 * i + 1])))
            FAIL("liberd-status", "constrained edges not sorted at " << i);
        Pt a, b;
        if (erd_cdt_vertex(cdt, pairs[2 * i], &a.x, &a.y) != ERD_OK ||
            erd_cdt_vertex(cdt, pairs[2 * i + 1], &b.x, &b.y) != ERD_OK)
            FAIL("liberd-status", "constrained edge with bad vertex id");
        out.push_back(canon_seg(a, b));
    }
    std::sort(out.begin(), out.end());
    return out;
}

static void liberd_validate(const erd_cdt *cdt, const char *when)
{
    erd_error err;
    erd_status st = erd_cdt_validate(cdt, &err);
    if (st != ERD_OK)
        FAIL("validate", "erd_cdt_validate " << when << ": " << erd_status_name(st) << ": "
                                             << err.message);
}

static uint32_t star_triangle(const erd_cdt *cdt, uint32_t v)
{
    uint32_t buf[64], count = 0;
    erd_status st = erd_cdt_vertex_star(cdt, v, buf, 64, &count);
    if (st == ERD_E_BUFFER_TOO_SMALL) {
        std::vector<uint32_t> big(count);
        st = erd_cdt_vertex_star(cdt, v, big.data(), count, &count);
        if (st == ERD_OK && count > 0)
            return big[0] / 3;
    }
    if (st != ERD_OK || count == 0)
        FAIL("liberd-status", "erd_cdt_vertex_star(" << v << ") = " << erd_status_name(st) << ", count " << count);
    uint32_t tv[3];
    if (erd_cdt_triangle(cdt, buf[0] / 3, tv, nullptr, nullptr) != ERD_OK || tv[buf[0] % 3] != v)
        FAIL("liberd-status", "erd_cdt_vertex_star(" << v << ")[0] = half-edge " << buf[0]
                                                     << " does not leave vertex " << v);
    return buf[0] / 3;
}

// erd_cdt_vertex_triangle: O(1) incident triangle, checked to hold v.
static uint32_t incident_triangle(const erd_cdt *cdt, uint32_t v)
{
    uint32_t t = erd_cdt_vertex_triangle(cdt, v), tv[3];
    if (t == ERD_NONE || erd_cdt_triangle(cdt, t, tv, nullptr, nullptr) != ERD_OK ||
        (tv[0] != v && tv[1] != v && tv[2] != v))
        FAIL("liberd-status", "erd_cdt_vertex_triangle(" << v << ") = " << t << ", not incident to the vertex");
    return t;
}

static bool tri_contains(const erd_cdt *cdt, uint32_t t, Pt p)
{
    uint32_t v[3];
    if (erd_cdt_triangle(cdt, t, v, nullptr, nullptr) != ERD_OK)
        return false;
    Pt q[3];
    for (int i = 0; i < 3; i++)
        erd_cdt_vertex(cdt, v[i], &q[i].x, &q[i].y);
    for (int i = 0; i < 3; i++)
        if (orient(q[i], q[(i + 1) % 3], p) < 0)
            return false;
    return true;
}

// ----------------------------------------------------------------- CGAL side

// The CGAL triangulation of a prefix of the script, used to decide refusals.
struct Cgal_replay {
    Cgal_cdt cdt;
    std::vector<Cgal_vertex> vh;  // per point number
};

static void cgal_insert_point(Cgal_replay &r, Pt p)
{
    Cgal_face hint = r.vh.empty() ? Cgal_face() : r.vh.back()->face();
    r.vh.push_back(r.cdt.insert(Cgal_point(p.x, p.y), hint));
}

static void cgal_add_corners(Cgal_replay &r, uint32_t w, uint32_t h)
{
    Pt c[4] = {{0, 0}, {(int32_t)w - 1, 0}, {(int32_t)w - 1, (int32_t)h - 1}, {0, (int32_t)h - 1}};
    for (int i = 0; i < 4; i++)
        r.cdt.insert(Cgal_point(c[i].x, c[i].y));
}

// Rebuild from scratch: corners, the points of ops[0..end), and the accepted
// constraints among them, in script order.
static void cgal_rebuild(Cgal_replay &r, const Case &c, size_t end, const std::vector<char> &accepted)
{
    r.cdt.clear();
    r.vh.clear();
    cgal_add_corners(r, c.w, c.h);
    for (size_t i = 0; i < end; i++) {
        const Op &op = c.ops[i];
        if (op.kind == OP_CONSTRAINT) {
            if (accepted[i])
                r.cdt.insert_constraint(r.vh[op.a], r.vh[op.b]);
        } else {
            for (const Pt &p : op.pts)
                cgal_insert_point(r, p);
        }
    }
}

static Pt cgal_pt(const Cgal_vertex &v)
{
    Pt p = {(int32_t)v->point().x(), (int32_t)v->point().y()};
    return p;
}

static std::vector<Tri> cgal_triangles(const Cgal_cdt &cdt)
{
    std::vector<Tri> out;
    for (Cgal_cdt::Finite_faces_iterator f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
        Pt p[3] = {cgal_pt(f->vertex(0)), cgal_pt(f->vertex(1)), cgal_pt(f->vertex(2))};
        if (orient(p[0], p[1], p[2]) <= 0)
            FAIL("harness-orientation", "CGAL face " << tri_str(canon_tri(p[0], p[1], p[2]))
                                                    << " has orient <= 0: convention assumption broken");
        out.push_back(canon_tri(p[0], p[1], p[2]));
    }
    std::sort(out.begin(), out.end());
    return out;
}

static std::vector<Seg> cgal_constrained(const Cgal_cdt &cdt)
{
    std::vector<Seg> out;
    for (Cgal_cdt::Finite_edges_iterator e = cdt.finite_edges_begin(); e != cdt.finite_edges_end(); ++e)
        if (cdt.is_constrained(*e))
            out.push_back(canon_seg(cgal_pt(e->first->vertex(Cgal_cdt::cw(e->second))),
                                    cgal_pt(e->first->vertex(Cgal_cdt::ccw(e->second)))));
    std::sort(out.begin(), out.end());
    return out;
}

template <class T, class F>
static std::string diff_text(const std::vector<T> &lib, const std::vector<T> &ref, F show)
{
    std::vector<T> only_lib, only_ref;
    std::set_difference(lib.begin(), lib.end(), ref.begin(), ref.end(), std::back_inserter(only_lib));
    std::set_difference(ref.begin(), ref.end(), lib.begin(), lib.end(), std::back_inserter(only_ref));
    std::ostringstream o;
    o << "liberd " << lib.size() << ", CGAL " << ref.size() << "; only in liberd " << only_lib.size()
      << ", only in CGAL " << only_ref.size();
    for (size_t i = 0; i < only_lib.size() && i < 6; i++)
        o << "\n    liberd only: " << show(only_lib[i]);
    for (size_t i = 0; i < only_ref.size() && i < 6; i++)
        o << "\n    CGAL only:   " << show(only_ref[i]);
    return o.str();
}

static void compare_with(const erd_cdt *cdt, const Cgal_cdt &ref, const char *when)
{
    std::vector<Seg> bits;
    std::vector<Tri> lt = liberd_triangles(cdt, &bits);
    std::vector<Seg> lc = liberd_constrained(cdt);
    if (bits != lc)
        FAIL("constrained-bits", "constrained bits of triangles disagree with erd_cdt_constrained_edges "
                                     << when << ": " << diff_text(bits, lc, seg_str));
    std::vector<Tri> ct = cgal_triangles(ref);
    if (erd_cdt_vertex_count(cdt) != ref.number_of_vertices())
        FAIL("vertex-count", when << ": liberd " << erd_cdt_vertex_count(cdt) << " vertices, CGAL "
                                  << ref.number_of_vertices());
    if (lt != ct)
        FAIL("triangles-differ", when << ": triangles: " << diff_text(lt, ct, tri_str));
    std::vector<Seg> cc = cgal_constrained(ref);
    if (lc != cc)
        FAIL("constrained-differ", when << ": constrained sub-edges: " << diff_text(lc, cc, seg_str));
}

// ------------------------------------------------------------------ run

struct Case_stats {
    uint64_t vertices = 0, triangles = 0, constrained = 0, constraints = 0, refused = 0;
};

struct Run_options {
    bool validate_each = false;  // erd_cdt_validate after every operation
    bool verbose = false;
};

static void run_case_inner(const Case &c, const Run_options &ro, std::string *summary, Case_stats *stats)
{
    Liberd L;
    erd_status st = erd_cdt_create(c.w, c.h, nullptr, &L.cdt);
    if (st != ERD_OK)
        FAIL("liberd-status", "erd_cdt_create(" << c.w << ", " << c.h << ") = " << erd_status_name(st));
    erd_cdt *cdt = L.cdt;
    const Pt corners[4] = {{0, 0}, {(int32_t)c.w - 1, 0}, {(int32_t)c.w - 1, (int32_t)c.h - 1},
                           {0, (int32_t)c.h - 1}};
    if (erd_cdt_vertex_count(cdt) != 4 || erd_cdt_triangle_count(cdt) != 2)
        FAIL("liberd-status", "fresh triangulation has " << erd_cdt_vertex_count(cdt) << " vertices, "
                                                         << erd_cdt_triangle_count(cdt) << " triangles");
    std::map<Pt, uint32_t> present;  // coordinates -> liberd vertex id
    for (uint32_t i = 0; i < 4; i++) {
        Pt q;
        erd_cdt_vertex(cdt, i, &q.x, &q.y);
        if (!(q == corners[i]))
            FAIL("liberd-status", "vertex " << i << " is (" << q.x << "," << q.y << "), not corner "
                                            << i);
        present[q] = i;
    }

    Cgal_replay rep;
    cgal_add_corners(rep, c.w, c.h);
    std::vector<uint32_t> vid;          // per point number
    std::vector<char> accepted(c.ops.size(), 0);
    uint32_t last_vertex = ERD_NONE;
    size_t refused = 0, nconstraints = 0;

    for (size_t oi = 0; oi < c.ops.size(); oi++) {
        const Op &op = c.ops[oi];
        if (op.kind == OP_CONSTRAINT) {
            nconstraints++;
            uint32_t a = vid[op.a], b = vid[op.b];
            if (a == b)
                FAIL("harness-case", "op " << oi << ": constraint between two copies of one point");
            st = erd_cdt_insert_constraint(cdt, a, b);
            if (st != ERD_OK && st != ERD_E_CROSSING)
                FAIL("liberd-status", "op " << oi << ": erd_cdt_insert_constraint = " << erd_status_name(st)
                                            << ": " << erd_cdt_last_error(cdt));
            bool cgal_refused = false;
            try {
                rep.cdt.insert_constraint(rep.vh[op.a], rep.vh[op.b]);
            } catch (const Cgal_cdt::Intersection_of_constraints_exception &) {
                cgal_refused = true;
            }
            bool lib_refused = st == ERD_E_CROSSING;
            if (lib_refused != cgal_refused)
                FAIL("refusal-mismatch", "op " << oi << " (constraint " << op.a << "-" << op.b << "): liberd "
                                               << (lib_refused ? "refused" : "accepted") << ", CGAL "
                                               << (cgal_refused ? "refused" : "accepted"));
            accepted[oi] = !lib_refused;
            if (cgal_refused) {
                refused++;
                // CGAL may have inserted part of the constraint: rebuild it, and
                // check that liberd was left unchanged (it must equal the CDT
                // without the refused constraint).
                cgal_rebuild(rep, c, oi, accepted);
                compare_with(cdt, rep.cdt, "after a refused constraint");
            }
        } else {
            for (const Pt &p : op.pts)
                if (p.x < 0 || p.y < 0 || (uint32_t)p.x >= c.w || (uint32_t)p.y >= c.h)
                    FAIL("harness-case", "op " << oi << ": point outside the domain");
            uint32_t before = erd_cdt_vertex_count(cdt);
            if (op.kind == OP_BULK) {
                std::vector<int32_t> xy;
                for (const Pt &p : op.pts) {
                    xy.push_back(p.x);
                    xy.push_back(p.y);
                }
                std::vector<uint32_t> ids(op.pts.size() + 1, ERD_NONE);
                st = erd_cdt_insert_points(cdt, op.pts.size(), xy.data(), ids.data());
                if (st != ERD_OK && st != ERD_DUPLICATE)
                    FAIL("liberd-status", "op " << oi << ": erd_cdt_insert_points(" << op.pts.size()
                                                << ") = " << erd_status_name(st) << ": " << erd_cdt_last_error(cdt));
                size_t fresh = 0;
                for (size_t i = 0; i < op.pts.size(); i++) {
                    Pt q;
                    if (erd_cdt_vertex(cdt, ids[i], &q.x, &q.y) != ERD_OK || !(q == op.pts[i]))
                        FAIL("liberd-status", "op " << oi << ": bulk id " << i << " = " << ids[i]
                                                    << " does not hold (" << op.pts[i].x << "," << op.pts[i].y << ")");
                    std::map<Pt, uint32_t>::iterator it = present.find(q);
                    if (it == present.end()) {
                        present[q] = ids[i];
                        fresh++;
                    } else if (it->second != ids[i]) {
                        FAIL("duplicate-id", "op " << oi << ": bulk point (" << q.x << "," << q.y << ") got id "
                                                   << ids[i] << ", already vertex " << it->second);
                    }
                    vid.push_back(ids[i]);
                }
                if (erd_cdt_vertex_count(cdt) != before + fresh)
                    FAIL("vertex-count", "op " << oi << ": bulk of " << op.pts.size() << " with " << fresh
                                               << " new points grew the vertex count by "
                                               << erd_cdt_vertex_count(cdt) - before);
                last_vertex = vid.back();
            } else {
                Pt p = op.pts[0];
                uint32_t hint = ERD_NONE;
                if (op.kind == OP_POINT_PREV && last_vertex != ERD_NONE) {
                    // alternate the two ways the API offers to get a hint near a vertex
                    hint = (oi & 1) ? star_triangle(cdt, last_vertex) : incident_triangle(cdt, last_vertex);
                } else if (op.kind == OP_POINT_LOCATE) {
                    st = erd_cdt_locate(cdt, p.x, p.y, ERD_NONE, &hint);
                    if (st != ERD_OK || hint >= erd_cdt_triangle_count(cdt) || !tri_contains(cdt, hint, p))
                        FAIL("locate", "op " << oi << ": erd_cdt_locate(" << p.x << "," << p.y
                                             << ") = " << erd_status_name(st) << ", triangle " << hint
                                             << " which does not contain the point");
                    if (last_vertex != ERD_NONE) {
                        // a second, hinted locate must agree on containment
                        uint32_t t2 = ERD_NONE;
                        st = erd_cdt_locate(cdt, p.x, p.y, star_triangle(cdt, last_vertex), &t2);
                        if (st != ERD_OK || !tri_contains(cdt, t2, p))
                            FAIL("locate", "op " << oi << ": hinted erd_cdt_locate(" << p.x << "," << p.y
                                                 << ") = " << erd_status_name(st) << ", triangle " << t2);
                    }
                } else if (op.kind == OP_POINT_FAR) {
                    hint = op.k % erd_cdt_triangle_count(cdt);
                }
                uint32_t v = ERD_NONE;
                st = erd_cdt_insert_point(cdt, p.x, p.y, hint, &v);
                std::map<Pt, uint32_t>::iterator it = present.find(p);
                if (it != present.end()) {
                    if (st != ERD_DUPLICATE || v != it->second)
                        FAIL("duplicate-id", "op " << oi << ": re-inserting (" << p.x << "," << p.y << ") (vertex "
                                                   << it->second << ") gave " << erd_status_name(st) << ", id " << v);
                } else {
                    if (st != ERD_OK)
                        FAIL("liberd-status", "op " << oi << ": erd_cdt_insert_point(" << p.x << "," << p.y
                                                    << ") = " << erd_status_name(st) << ": " << erd_cdt_last_error(cdt));
                    Pt q;
                    if (erd_cdt_vertex(cdt, v, &q.x, &q.y) != ERD_OK || !(q == p) ||
                        erd_cdt_vertex_count(cdt) != before + 1)
                        FAIL("liberd-status", "op " << oi << ": new vertex id " << v << " does not hold ("
                                                    << p.x << "," << p.y << ") or count did not grow by 1");
                    present[p] = v;
                }
                vid.push_back(v);
                last_vertex = v;
            }
            for (const Pt &p : op.pts)
                cgal_insert_point(rep, p);
        }
        if (ro.validate_each)
            liberd_validate(cdt, ("after op " + std::to_string(oi)).c_str());
    }
    liberd_validate(cdt, "at the end");

    // The oracle: a fresh CGAL CDT of the final points and accepted constraints.
    Cgal_replay fresh;
    cgal_add_corners(fresh, c.w, c.h);
    for (const Op &op : c.ops)
        for (const Pt &p : op.pts)
            cgal_insert_point(fresh, p);
    for (size_t oi = 0; oi < c.ops.size(); oi++)
        if (c.ops[oi].kind == OP_CONSTRAINT && accepted[oi])
            fresh.cdt.insert_constraint(fresh.vh[c.ops[oi].a], fresh.vh[c.ops[oi].b]);
    compare_with(cdt, fresh.cdt, "final");
    {
        Liberd copy;
        st = erd_cdt_clone(cdt, &copy.cdt);
        if (st != ERD_OK)
            FAIL("liberd-status", "erd_cdt_clone = " << erd_status_name(st));
        liberd_validate(copy.cdt, "of the clone");
        compare_with(copy.cdt, fresh.cdt, "clone");
    }
    if (cgal_triangles(rep.cdt) != cgal_triangles(fresh.cdt))
        FAIL("harness-cgal-order", "CGAL's replayed and fresh triangulations differ: the oracle itself "
                                   "depends on insertion order");
    if (stats) {
        stats->vertices = erd_cdt_vertex_count(cdt);
        stats->triangles = erd_cdt_triangle_count(cdt);
        stats->constrained = erd_cdt_constrained_edge_count(cdt);
        stats->constraints = nconstraints;
        stats->refused = refused;
    }
    if (summary) {
        std::ostringstream o;
        o << erd_cdt_vertex_count(cdt) << " vertices, " << erd_cdt_triangle_count(cdt) << " triangles, "
          << erd_cdt_constrained_edge_count(cdt) << " constrained sub-edges, " << nconstraints
          << " constraints of which " << refused << " refused by both";
        *summary = o.str();
    }
}

static Outcome run_case(const Case &c, const Run_options &ro, std::string *summary = nullptr,
                        Case_stats *stats = nullptr)
{
    Outcome out;
    try {
        run_case_inner(c, ro, summary, stats);
    } catch (const Fail &f) {
        out.kind = f.kind;
        out.detail = f.detail;
    } catch (const std::exception &e) {
        out.kind = "harness-exception";
        out.detail = std::string("unexpected C++ exception (CGAL precondition?): ") + e.what();
    }
    return out;
}

// Run in a child process so that crashes and hangs of the library become
// ordinary failure kinds ("crash", "timeout") the shrinker can work with.
static Outcome run_case_isolated(const Case &c, const Run_options &ro, unsigned timeout_s)
{
    int fds[2];
    if (pipe(fds) != 0)
        return run_case(c, ro);
    fflush(stdout);
    fflush(stderr);
    pid_t pid = fork();
    if (pid < 0) {
        close(fds[0]);
        close(fds[1]);
        return run_case(c, ro);
    }
    if (pid == 0) {
        close(fds[0]);
        signal(SIGALRM, SIG_DFL);
        alarm(timeout_s);
        Outcome o = run_case(c, ro);
        std::string msg = o.kind + '\n' + o.detail;
        size_t off = 0;
        while (off < msg.size()) {
            ssize_t k = write(fds[1], msg.data() + off, msg.size() - off);
            if (k <= 0)
                break;
            off += (size_t)k;
        }
        _exit(0);
    }
    close(fds[1]);
    std::string msg;
    char buf[4096];
    for (;;) {
        ssize_t k = read(fds[0], buf, sizeof buf);
        if (k < 0 && errno == EINTR)
            continue;
        if (k <= 0)
            break;
        msg.append(buf, (size_t)k);
    }
    close(fds[0]);
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    Outcome o;
    if (WIFSIGNALED(status)) {
        int sig = WTERMSIG(status);
        o.kind = sig == SIGALRM ? "timeout" : "crash";
        o.detail = std::string("child died of signal ") + strsignal(sig);
        return o;
    }
    size_t nl = msg.find('\n');
    if (nl == std::string::npos) {
        o.kind = "crash";
        o.detail = "child exited without a result";
        return o;
    }
    o.kind = msg.substr(0, nl);
    o.detail = msg.substr(nl + 1);
    return o;
}

// ----------------------------------------------------------------- shrink

// Remove point number `p` from the script: constraints using it go, higher
// point numbers move down by one.
static Case drop_point(const Case &c, size_t op_index, size_t idx_in_op, uint32_t pnum)
{
    Case r = c;
    r.ops.clear();
    for (size_t i = 0; i < c.ops.size(); i++) {
        Op op = c.ops[i];
        if (i == op_index) {
            op.pts.erase(op.pts.begin() + (ptrdiff_t)idx_in_op);
            if (op.pts.empty())
                continue;
        } else if (op.kind == OP_CONSTRAINT) {
            if (op.a == pnum || op.b == pnum)
                continue;
            if (op.a > pnum) op.a--;
            if (op.b > pnum) op.b--;
        }
        r.ops.push_back(op);
    }
    return r;
}

// Drop a set of whole operations (a chunk [lo, hi)).
static Case drop_ops(const Case &c, size_t lo, size_t hi)
{
    // Point numbers removed by the chunk; constraints using them go too.
    std::vector<uint32_t> first(c.ops.size() + 1, 0);
    for (size_t i = 0; i < c.ops.size(); i++)
        first[i + 1] = first[i] + (uint32_t)c.ops[i].pts.size();
    uint32_t plo = first[lo], phi = first[hi], removed = phi - plo;
    Case r = c;
    r.ops.clear();
    for (size_t i = 0; i < c.ops.size(); i++) {
        if (i >= lo && i < hi)
            continue;
        Op op = c.ops[i];
        if (op.kind == OP_CONSTRAINT) {
            if ((op.a >= plo && op.a < phi) || (op.b >= plo && op.b < phi))
                continue;
            if (op.a >= phi) op.a -= removed;
            if (op.b >= phi) op.b -= removed;
        }
        r.ops.push_back(op);
    }
    return r;
}

static Case shrink(const Case &c0, const Outcome &fail0, const Run_options &ro, size_t budget, size_t *runs)
{
    Case best = c0;
    *runs = 0;
    auto still_fails = [&](const Case &cand) {
        if (*runs >= budget)
            return false;
        ++*runs;
        Outcome o = run_case_isolated(cand, ro, 60);
        return o.kind == fail0.kind;
    };
    bool progress = true;
    while (progress && *runs < budget) {
        progress = false;
        // 1. whole operations, in halving chunks
        for (size_t chunk = std::max<size_t>(1, best.ops.size() / 2); chunk >= 1; chunk /= 2) {
            for (size_t lo = 0; lo < best.ops.size() && *runs < budget;) {
                size_t hi = std::min(best.ops.size(), lo + chunk);
                Case cand = drop_ops(best, lo, hi);
                if (still_fails(cand)) {
                    best = cand;
                    progress = true;
                } else {
                    lo = hi;
                }
            }
            if (chunk == 1)
                break;
        }
        // 2. single points inside bulk operations
        for (size_t i = 0; i < best.ops.size() && *runs < budget; i++) {
            if (best.ops[i].kind != OP_BULK)
                continue;
            for (size_t j = 0; i < best.ops.size() && best.ops[i].kind == OP_BULK &&
                               j < best.ops[i].pts.size() && *runs < budget;) {
                uint32_t pnum = 0;
                for (size_t q = 0; q < i; q++)
                    pnum += (uint32_t)best.ops[q].pts.size();
                Case cand = drop_point(best, i, j, pnum + (uint32_t)j);
                if (still_fails(cand)) {
                    bool op_gone = best.ops[i].pts.size() == 1;
                    best = cand;
                    progress = true;
                    if (op_gone)
                        break;  // op i is now the next operation: it is
                                // looked at when the outer loop moves on
                } else {
                    j++;
                }
            }
        }
        // 3. simpler operation kinds: hints -> no hint, bulk of 1 -> point
        for (size_t i = 0; i < best.ops.size() && *runs < budget; i++) {
            Op &op = best.ops[i];
            if (op.kind == OP_POINT_PREV || op.kind == OP_POINT_LOCATE || op.kind == OP_POINT_FAR ||
                (op.kind == OP_BULK && op.pts.size() == 1)) {
                Case cand = best;
                cand.ops[i].kind = OP_POINT;
                cand.ops[i].k = 0;
                if (still_fails(cand)) {
                    best = cand;
                    progress = true;
                }
            }
        }
    }
    return best;
}

// ---------------------------------------------------------------- generate

struct Gen {
    std::string name;
    uint32_t w = 2, h = 2;
    std::vector<Pt> pre;                            // before/among the constraints
    std::vector<std::pair<uint32_t, uint32_t>> con; // indices into pre
    std::vector<Pt> post;                           // after all constraints
};

static Pt rand_pt(Rng &r, uint32_t w, uint32_t h)
{
    Pt p = {(int32_t)r.below(w), (int32_t)r.below(h)};
    return p;
}

static void pick_domain(Rng &r, Gen &g, uint32_t small_max)
{
    uint32_t k = r.below(10);
    if (k < 6) {
        g.w = 2 + r.below(small_max);
        g.h = 2 + r.below(small_max);
    } else if (k < 9) {
        g.w = 2 + r.below(2000);
        g.h = 2 + r.below(2000);
    } else {
        g.w = r.chance(0.5) ? 65535 : 2 + r.below(65534);
        g.h = r.chance(0.5) ? 65535 : 2 + r.below(65534);
    }
}

static uint32_t gcd_u(uint32_t a, uint32_t b)
{
    while (b) {
        uint32_t t = a % b;
        a = b;
        b = t;
    }
    return a;
}

// Lattice points strictly inside segment p-q.
static std::vector<Pt> lattice_on(Pt p, Pt q)
{
    int32_t dx = q.x - p.x, dy = q.y - p.y;
    uint32_t g = gcd_u((uint32_t)std::abs(dx), (uint32_t)std::abs(dy));
    std::vector<Pt> out;
    for (uint32_t t = 1; t < g; t++) {
        Pt m = {p.x + dx / (int32_t)g * (int32_t)t, p.y + dy / (int32_t)g * (int32_t)t};
        out.push_back(m);
    }
    return out;
}

static std::vector<Pt> bresenham(Pt a, Pt b)
{
    std::vector<Pt> out;
    int32_t dx = std::abs(b.x - a.x), sx = a.x < b.x ? 1 : -1;
    int32_t dy = -std::abs(b.y - a.y), sy = a.y < b.y ? 1 : -1;
    int32_t err = dx + dy, x = a.x, y = a.y;
    for (int guard = 0; guard < 200000; guard++) {
        Pt p = {x, y};
        out.push_back(p);
        if (x == b.x && y == b.y)
            break;
        int32_t e2 = 2 * err;
        if (e2 >= dy) { err += dy; x += sx; }
        if (e2 <= dx) { err += dx; y += sy; }
    }
    return out;
}

// Midpoint circle, returned in angular order around the centre.
static std::vector<Pt> bresenham_circle(Pt c, int32_t rad)
{
    std::vector<Pt> oct;
    int32_t x = 0, y = rad, d = 1 - rad;
    while (x <= y) {
        Pt p = {x, y};
        oct.push_back(p);
        if (d < 0) {
            d += 2 * x + 3;
        } else {
            d += 2 * (x - y) + 5;
            y--;
        }
        x++;
    }
    std::set<Pt> all;
    for (const Pt &p : oct) {
        int32_t xs[8] = {p.x, p.y, p.y, p.x, -p.x, -p.y, -p.y, -p.x};
        int32_t ys[8] = {p.y, p.x, -p.x, -p.y, -p.y, -p.x, p.x, p.y};
        for (int i = 0; i < 8; i++) {
            Pt q = {c.x + xs[i], c.y + ys[i]};
            all.insert(q);
        }
    }
    std::vector<Pt> out(all.begin(), all.end());
    std::sort(out.begin(), out.end(), [c](const Pt &a, const Pt &b) {
        return std::atan2((double)(a.y - c.y), (double)(a.x - c.x)) <
               std::atan2((double)(b.y - c.y), (double)(b.x - c.x));
    });
    return out;
}

static bool inside(const Gen &g, Pt p)
{
    return p.x >= 0 && p.y >= 0 && (uint32_t)p.x < g.w && (uint32_t)p.y < g.h;
}

// Add constraints between random pre points; `filter` rejects proper
// crossings with constraints already chosen (so none should be refused).
static void random_constraints(Rng &r, Gen &g, uint32_t m, bool filter, uint32_t max_len)
{
    uint32_t n = (uint32_t)g.pre.size();
    if (n < 2)
        return;
    for (uint32_t tries = 0; tries < 20 * m && g.con.size() < m; tries++) {
        uint32_t a = r.below(n), b = r.below(n);
        Pt pa = g.pre[a], pb = g.pre[b];
        if (pa == pb)
            continue;
        if (max_len && (uint32_t)(std::abs(pa.x - pb.x) + std::abs(pa.y - pb.y)) > max_len)
            continue;
        bool ok = true;
        if (filter)
            for (const auto &e : g.con)
                if (proper_cross(pa, pb, g.pre[e.first], g.pre[e.second])) {
                    ok = false;
                    break;
                }
        if (ok)
            g.con.push_back(std::make_pair(a, b));
        if (ok && r.chance(0.05))  // the same constraint again, reversed
            g.con.push_back(std::make_pair(b, a));
    }
}

// Points exactly on chosen constraints (inserted after them).
static void points_on_constraints(Rng &r, Gen &g, double frac)
{
    for (const auto &e : g.con) {
        std::vector<Pt> on = lattice_on(g.pre[e.first], g.pre[e.second]);
        for (const Pt &p : on)
            if (r.chance(frac))
                g.post.push_back(p);
    }
}

static uint32_t size_class(Rng &r, bool medium)
{
    if (medium)
        return 800 + r.below(r.chance(0.1) ? 30000 : 4000);
    uint32_t k = r.below(10);
    return k < 4 ? 1 + r.below(12) : k < 8 ? 10 + r.below(60) : 60 + r.below(300);
}

static void gen_uniform(Rng &r, Gen &g, bool medium)
{
    g.name = "uniform random";
    pick_domain(r, g, 30);
    uint32_t n = size_class(r, medium);
    for (uint32_t i = 0; i < n; i++)
        g.pre.push_back(rand_pt(r, g.w, g.h));
    if (r.chance(0.3))
        random_constraints(r, g, 1 + r.below(n / 4 + 1), true, 0);
}

static void gen_dense(Rng &r, Gen &g, bool medium)
{
    g.name = "dense lattice subset";
    uint32_t side = medium ? 60 + r.below(60) : 3 + r.below(26);
    g.w = side + r.below(side / 2 + 1);
    g.h = side + r.below(side / 2 + 1);
    double d = 0.15 + 0.8 * r.unit();
    for (uint32_t y = 0; y < g.h; y++)
        for (uint32_t x = 0; x < g.w; x++)
            if (r.chance(d)) {
                Pt p = {(int32_t)x, (int32_t)y};
                g.pre.push_back(p);
            }
    // shuffled so the scheduler's chunks are not raster-ordered
    for (size_t i = g.pre.size(); i > 1; i--)
        std::swap(g.pre[i - 1], g.pre[r.below((uint32_t)i)]);
    if (r.chance(0.4))  // unfiltered half the time: crossings at vertices or between them
        random_constraints(r, g, 1 + r.below(12), r.chance(0.5), g.w / 2 + 2);
}

static void gen_grid(Rng &r, Gen &g, bool medium)
{
    g.name = "full grid";
    uint32_t step = r.chance(0.7) ? 1 : 2 + r.below(5);
    uint32_t nx = medium ? 50 + r.below(60) : 2 + r.below(18), ny = medium ? 50 + r.below(60) : 2 + r.below(18);
    uint32_t ox = 0, oy = 0;
    if (r.chance(0.3)) {
        ox = r.below(5);
        oy = r.below(5);
    }
    g.w = ox + (nx - 1) * step + 1 + (r.chance(0.3) ? r.below(4) : 0);
    g.h = oy + (ny - 1) * step + 1 + (r.chance(0.3) ? r.below(4) : 0);
    for (uint32_t j = 0; j < ny; j++)
        for (uint32_t i = 0; i < nx; i++) {
            Pt p = {(int32_t)(ox + i * step), (int32_t)(oy + j * step)};
            g.pre.push_back(p);
        }
    if (r.chance(0.5))
        for (size_t i = g.pre.size(); i > 1; i--)
            std::swap(g.pre[i - 1], g.pre[r.below((uint32_t)i)]);
    if (r.chance(0.4)) {
        random_constraints(r, g, 1 + r.below(8), r.chance(0.6), r.chance(0.5) ? 4 : 0);
        if (step > 1 && r.chance(0.5))
            points_on_constraints(r, g, 0.7);
    }
}

static void gen_clustered(Rng &r, Gen &g, bool medium)
{
    g.name = "clustered";
    pick_domain(r, g, 200);
    uint32_t n = size_class(r, medium), k = 1 + r.below(5);
    std::vector<Pt> centres;
    for (uint32_t i = 0; i < k; i++)
        centres.push_back(rand_pt(r, g.w, g.h));
    for (uint32_t i = 0; i < n; i++) {
        Pt c = centres[r.below(k)];
        int32_t spread = 1 + (int32_t)r.below(r.chance(0.5) ? 4 : 40);
        // sum of uniforms: a rough bell shape
        int32_t dx = r.range(-spread, spread) + r.range(-spread, spread);
        int32_t dy = r.range(-spread, spread) + r.range(-spread, spread);
        Pt p = {std::min<int32_t>(std::max<int32_t>(c.x + dx, 0), (int32_t)g.w - 1),
                std::min<int32_t>(std::max<int32_t>(c.y + dy, 0), (int32_t)g.h - 1)};
        g.pre.push_back(p);
    }
    if (r.chance(0.3))
        random_constraints(r, g, 1 + r.below(10), true, 0);
}

static void gen_collinear(Rng &r, Gen &g, bool medium)
{
    g.name = "collinear-heavy";
    pick_domain(r, g, 60);
    uint32_t lines = 1 + r.below(medium ? 30 : 5);
    static const int32_t dirs[][2] = {{1, 0}, {0, 1}, {1, 1}, {1, -1}, {2, 1}, {1, 2}, {3, -2}, {1, 3}, {5, 2}};
    for (uint32_t l = 0; l < lines; l++) {
        const int32_t *d = dirs[r.below(9)];
        int32_t sx = d[0], sy = d[1];
        int32_t scale = 1 + (int32_t)r.below(r.chance(0.5) ? 1 : 1 + std::min<uint32_t>(g.w, g.h) / 8);
        sx *= scale;
        sy *= scale;
        Pt p0;
        uint32_t kind = r.below(4);
        if (kind == 0) { // on the border
            p0.x = r.chance(0.5) ? 0 : (int32_t)g.w - 1;
            p0.y = 0;
            if (r.chance(0.5)) { sx = 0; sy = std::abs(scale); } else { p0.x = 0; p0.y = r.chance(0.5) ? 0 : (int32_t)g.h - 1; sx = std::abs(scale); sy = 0; }
        } else {
            p0 = rand_pt(r, g.w, g.h);
        }
        uint32_t len = 2 + r.below(medium ? 200 : 30);
        std::vector<uint32_t> idx;
        for (uint32_t t = 0; t < len; t++) {
            Pt p = {p0.x + sx * (int32_t)t, p0.y + sy * (int32_t)t};
            if (!inside(g, p))
                break;
            if (r.chance(0.8)) {
                idx.push_back((uint32_t)g.pre.size());
                g.pre.push_back(p);
            }
        }
        // constraints along the line through many collinear vertices,
        // sometimes overlapping
        if (idx.size() >= 2 && r.chance(0.6)) {
            uint32_t a = r.below((uint32_t)idx.size()), b = r.below((uint32_t)idx.size());
            if (!(g.pre[idx[a]] == g.pre[idx[b]]))
                g.con.push_back(std::make_pair(idx[a], idx[b]));
            if (r.chance(0.5)) {
                a = r.below((uint32_t)idx.size());
                b = r.below((uint32_t)idx.size());
                if (!(g.pre[idx[a]] == g.pre[idx[b]]))
                    g.con.push_back(std::make_pair(idx[a], idx[b]));
            }
        }
    }
    uint32_t extra = r.below(medium ? 500 : 20);
    for (uint32_t i = 0; i < extra; i++)
        g.pre.push_back(rand_pt(r, g.w, g.h));
    if (r.chance(0.5))
        points_on_constraints(r, g, 0.5);
}

static void gen_image(Rng &r, Gen &g, bool medium)
{
    g.name = "image-like polylines";
    g.w = medium ? 200 + r.below(400) : 16 + r.below(80);
    g.h = medium ? 200 + r.below(400) : 16 + r.below(80);
    uint32_t curves = 1 + r.below(medium ? 25 : 5);
    for (uint32_t c = 0; c < curves; c++) {
        std::vector<Pt> pix;
        bool closed = false;
        if (r.chance(0.6)) {
            Pt a = rand_pt(r, g.w, g.h), b = rand_pt(r, g.w, g.h);
            if (a == b)
                continue;
            pix = bresenham(a, b);
        } else {
            int32_t maxr = (int32_t)std::min(g.w, g.h) / 2 - 1;
            if (maxr < 2)
                continue;
            int32_t rad = 1 + (int32_t)r.below((uint32_t)maxr);
            Pt ctr = {rad + (int32_t)r.below(g.w - 2 * (uint32_t)rad), rad + (int32_t)r.below(g.h - 2 * (uint32_t)rad)};
            pix = bresenham_circle(ctr, rad);
            closed = true;
        }
        uint32_t step = 1 + r.below(6);
        uint32_t base = (uint32_t)g.pre.size();
        bool all_pixels = r.chance(0.7);
        std::vector<uint32_t> poly;
        for (size_t i = 0; i < pix.size(); i++) {
            bool vertex = i % step == 0 || i + 1 == pix.size();
            if (vertex || all_pixels) {
                if (vertex)
                    poly.push_back((uint32_t)g.pre.size());
                g.pre.push_back(pix[i]);
            }
        }
        (void)base;
        for (size_t i = 1; i < poly.size(); i++)
            if (!(g.pre[poly[i - 1]] == g.pre[poly[i]]))
                g.con.push_back(std::make_pair(poly[i - 1], poly[i]));
        if (closed && poly.size() > 2 && !(g.pre[poly.back()] == g.pre[poly[0]]))
            g.con.push_back(std::make_pair(poly.back(), poly[0]));
    }
    uint32_t bg = r.below(medium ? 2000 : 40);
    for (uint32_t i = 0; i < bg; i++)
        g.pre.push_back(rand_pt(r, g.w, g.h));
    if (r.chance(0.4))
        points_on_constraints(r, g, 0.3);
}

static void gen_noncrossing(Rng &r, Gen &g, bool medium)
{
    g.name = "random non-crossing constraints";
    pick_domain(r, g, 40);
    uint32_t n = medium ? 500 + r.below(1500) : 4 + r.below(120);
    for (uint32_t i = 0; i < n; i++)
        g.pre.push_back(rand_pt(r, g.w, g.h));
    random_constraints(r, g, 1 + r.below(medium ? 300 : 40), true, 0);
}

static void gen_crossing(Rng &r, Gen &g, bool medium)
{
    g.name = "random constraints (crossings refused)";
    pick_domain(r, g, 25);
    uint32_t n = medium ? 300 + r.below(500) : 4 + r.below(60);
    for (uint32_t i = 0; i < n; i++)
        g.pre.push_back(rand_pt(r, g.w, g.h));
    random_constraints(r, g, 1 + r.below(medium ? 40 : 12), false, 0);
}

static void gen_on_constraint(Rng &r, Gen &g, bool medium)
{
    g.name = "points inserted later on constraints";
    g.w = 4 + r.below(medium ? 500 : 60);
    g.h = 4 + r.below(medium ? 500 : 60);
    uint32_t n = medium ? 300 + r.below(1000) : 3 + r.below(60);
    for (uint32_t i = 0; i < n; i++)
        g.pre.push_back(rand_pt(r, g.w, g.h));
    random_constraints(r, g, 1 + r.below(medium ? 100 : 10), true, 0);
    // a border constraint now and then
    if (r.chance(0.3)) {
        Pt a = {0, (int32_t)r.below(g.h)}, b = {0, (int32_t)r.below(g.h)};
        if (!(a == b)) {
            g.pre.push_back(a);
            g.pre.push_back(b);
            g.con.push_back(std::make_pair((uint32_t)g.pre.size() - 2, (uint32_t)g.pre.size() - 1));
        }
    }
    points_on_constraints(r, g, 0.2 + 0.8 * r.unit());
    // and duplicates of constraint endpoints
    for (size_t i = 0; i < g.con.size() && i < 5; i++)
        g.post.push_back(g.pre[g.con[i].first]);
}

// Large-domain degeneracies: many exactly cocircular lattice points (radii
// whose square has many representations as a sum of two squares) and the
// extremal incircle configuration at the maximal domain size.
static void gen_cocircular(Rng &r, Gen &g, bool medium)
{
    g.name = "cocircular / extreme coordinates";
    static const int64_t radii[] = {5, 25, 65, 325, 1105, 5525, 32045};
    g.w = 65535;
    g.h = 65535;
    if (r.chance(0.3)) {
        g.w = 2 + r.below(65534);
        g.h = 2 + r.below(65534);
    }
    int64_t R = radii[r.below(medium ? 7 : 6)];
    int64_t maxr = std::min<int64_t>(g.w, g.h) / 2 - 1;
    while (R > maxr && R > 5)
        R = R == 32045 ? 5525 : R == 5525 ? 1105 : R == 1105 ? 325 : R == 325 ? 65 : R == 65 ? 25 : 5;
    if (R <= maxr) {
        Pt c = {(int32_t)(R + r.below((uint32_t)(g.w - 2 * R))), (int32_t)(R + r.below((uint32_t)(g.h - 2 * R)))};
        double keep = medium ? 1.0 : 0.3 + 0.7 * r.unit();
        for (int64_t x = -R; x <= R; x++) {
            int64_t y2 = R * R - x * x;
            int64_t y = (int64_t)std::llround(std::sqrt((double)y2));
            while (y * y > y2) y--;
            while ((y + 1) * (y + 1) <= y2) y++;
            if (y * y != y2)
                continue;
            for (int s = -1; s <= 1; s += 2) {
                if (y == 0 && s > 0)
                    continue;
                Pt p = {(int32_t)(c.x + x), (int32_t)(c.y + s * y)};
                if (r.chance(keep))
                    g.pre.push_back(p);
            }
        }
        if (r.chance(0.5)) {
            g.pre.push_back(c);
        }
    }
    // extremal incircle configuration a=(0,0), b=(0,M), c=(M/2,M/2), d=(M,0)
    int32_t Mx = (int32_t)g.w - 1, My = (int32_t)g.h - 1;
    Pt ext[] = {{Mx / 2, My / 2}, {0, My / 2}, {Mx / 2, 0}, {Mx, My / 2}, {Mx / 2, My},
                {1, 1}, {Mx - 1, My - 1}, {1, My - 1}, {Mx - 1, 1}};
    for (const Pt &p : ext)
        if (r.chance(0.6))
            g.pre.push_back(p);
    uint32_t extra = r.below(medium ? 300 : 15);
    for (uint32_t i = 0; i < extra; i++)
        g.pre.push_back(rand_pt(r, g.w, g.h));
    for (size_t i = g.pre.size(); i > 1; i--)
        std::swap(g.pre[i - 1], g.pre[r.below((uint32_t)i)]);
    if (r.chance(0.4))
        random_constraints(r, g, 1 + r.below(6), true, 0);
}

// Constraint-heavy configurations: dense unfiltered constraints in a full
// grid, the domain border as constraints with points added on it later,
// fans of constraints sharing one vertex, nested closed loops, and long
// constraints spanning the domain across many edges.
static void gen_stress(Rng &r, Gen &g, bool medium)
{
    uint32_t kind = r.below(5);
    if (kind == 0) {
        g.name = "stress: grid with dense constraints";
        uint32_t side = medium ? 40 + r.below(40) : 4 + r.below(16);
        g.w = g.h = side;
        for (uint32_t y = 0; y < side; y++)
            for (uint32_t x = 0; x < side; x++)
                g.pre.push_back(Pt{(int32_t)x, (int32_t)y});
        random_constraints(r, g, side * (medium ? 3 : 2), r.chance(0.5), r.chance(0.5) ? 3 : 0);
        points_on_constraints(r, g, 1.0);  // all duplicates of grid points
    } else if (kind == 1) {
        g.name = "stress: border constraints";
        g.w = 3 + r.below(medium ? 2000 : 60);
        g.h = 3 + r.below(medium ? 2000 : 60);
        int32_t W = (int32_t)g.w - 1, H = (int32_t)g.h - 1;
        Pt c[4] = {{0, 0}, {W, 0}, {W, H}, {0, H}};
        for (int i = 0; i < 4; i++)
            g.pre.push_back(c[i]);
        for (int i = 0; i < 4; i++)
            if (r.chance(0.8))
                g.con.push_back(std::make_pair((uint32_t)i, (uint32_t)((i + 1) % 4)));
        uint32_t n = medium ? 500 : 3 + r.below(30);
        for (uint32_t i = 0; i < n; i++)
            g.pre.push_back(rand_pt(r, g.w, g.h));
        for (uint32_t i = 0; i < n / 2 + 2; i++) {  // later points on the border
            Pt p = rand_pt(r, g.w, g.h);
            switch (r.below(4)) {
            case 0: p.y = 0; break;
            case 1: p.x = W; break;
            case 2: p.y = H; break;
            default: p.x = 0; break;
            }
            g.post.push_back(p);
        }
        random_constraints(r, g, 1 + r.below(6), true, 0);
    } else if (kind == 2) {
        g.name = "stress: fans of constraints";
        pick_domain(r, g, 50);
        uint32_t n = medium ? 800 : 5 + r.below(60);
        for (uint32_t i = 0; i < n; i++)
            g.pre.push_back(rand_pt(r, g.w, g.h));
        uint32_t hubs = 1 + r.below(3);
        for (uint32_t h = 0; h < hubs; h++) {
            uint32_t hub = r.below(n), spokes = 2 + r.below(medium ? 60 : 12);
            for (uint32_t k = 0; k < spokes; k++) {
                uint32_t o = r.below(n);
                if (!(g.pre[o] == g.pre[hub]))
                    g.con.push_back(std::make_pair(hub, o));
            }
        }
        if (r.chance(0.5))
            points_on_constraints(r, g, 0.5);
    } else if (kind == 3) {
        g.name = "stress: nested closed loops";
        g.w = g.h = 20 + r.below(medium ? 1000 : 200);
        uint32_t loops = 1 + r.below(medium ? 12 : 5);
        Pt ctr = {(int32_t)g.w / 2, (int32_t)g.h / 2};
        for (uint32_t l = 1; l <= loops; l++) {
            int32_t rad = (int32_t)(l * (g.w / 2 - 2) / loops);
            uint32_t sides = 3 + r.below(10), first = (uint32_t)g.pre.size();
            for (uint32_t k = 0; k < sides; k++) {
                double a = 6.283185307179586 * (k + 0.3 * r.unit()) / sides;
                Pt p = {ctr.x + (int32_t)std::lround(rad * std::cos(a)), ctr.y + (int32_t)std::lround(rad * std::sin(a))};
                g.pre.push_back(p);
            }
            for (uint32_t k = 0; k < sides; k++) {
                uint32_t a = first + k, b = first + (k + 1) % sides;
                if (!(g.pre[a] == g.pre[b]))
                    g.con.push_back(std::make_pair(a, b));
            }
        }
        uint32_t n = medium ? 2000 : 5 + r.below(100);
        for (uint32_t i = 0; i < n; i++)
            (r.chance(0.5) ? g.pre : g.post).push_back(rand_pt(r, g.w, g.h));
        points_on_constraints(r, g, 0.3);
    } else {
        g.name = "stress: long constraints across many edges";
        g.w = r.chance(0.5) ? 65535 : 2 + r.below(65534);
        g.h = r.chance(0.5) ? 65535 : 2 + r.below(65534);
        uint32_t n = medium ? 3000 : 20 + r.below(300);
        for (uint32_t i = 0; i < n; i++)
            g.pre.push_back(rand_pt(r, g.w, g.h));
        // endpoints near opposite sides
        uint32_t m = 1 + r.below(medium ? 30 : 6);
        for (uint32_t k = 0; k < m; k++) {
            Pt a = {(int32_t)r.below(g.w / 16 + 1), (int32_t)r.below(g.h)};
            Pt b = {(int32_t)(g.w - 1 - r.below(g.w / 16 + 1)), (int32_t)r.below(g.h)};
            if (r.chance(0.5)) {
                a = Pt{(int32_t)r.below(g.w), (int32_t)r.below(g.h / 16 + 1)};
                b = Pt{(int32_t)r.below(g.w), (int32_t)(g.h - 1 - r.below(g.h / 16 + 1))};
            }
            if (a == b)
                continue;
            g.pre.push_back(a);
            g.pre.push_back(b);
            g.con.push_back(std::make_pair((uint32_t)g.pre.size() - 2, (uint32_t)g.pre.size() - 1));
        }
        points_on_constraints(r, g, 0.5);
    }
}

typedef void (*Gen_fn)(Rng &, Gen &, bool);
static const Gen_fn generators[] = {gen_uniform,   gen_dense,      gen_grid,          gen_clustered,
                                    gen_collinear, gen_image,      gen_noncrossing,   gen_crossing,
                                    gen_on_constraint, gen_cocircular, gen_stress};
static const size_t n_generators = sizeof generators / sizeof generators[0];

static Op point_op(Rng &r, Pt p, uint32_t mode)
{
    Op op;
    op.a = op.b = op.k = 0;
    op.pts.push_back(p);
    switch (mode) {
    case 0: op.kind = OP_POINT; break;
    case 1: op.kind = OP_POINT_PREV; break;
    case 2: op.kind = OP_POINT_LOCATE; break;
    case 3: op.kind = OP_POINT_FAR; op.k = (uint32_t)r.next(); break;
    default: {
        uint32_t k = r.below(4);
        return point_op(r, p, k);
    }
    }
    return op;
}

// Turn a generated point set into a script: insertion order, bulk chunks or
// single inserts with a hint style, constraints interleaved as soon as (or
// some time after) both endpoints exist, late points after all constraints.
static Case schedule(Rng &r, const Gen &g, uint64_t seed, size_t index)
{
    Case c;
    {
        std::ostringstream o;
        o << "case " << index << ": " << g.name << " (seed 0x" << std::hex << seed << std::dec << ")";
        c.name = o.str();
    }
    c.category = g.name;
    c.w = g.w;
    c.h = g.h;
    size_t n = g.pre.size();
    std::vector<uint32_t> order(n);
    for (size_t i = 0; i < n; i++)
        order[i] = (uint32_t)i;
    uint32_t order_kind = r.below(3);
    if (order_kind == 1) {
        for (size_t i = n; i > 1; i--)
            std::swap(order[i - 1], order[r.below((uint32_t)i)]);
    } else if (order_kind == 2) {
        std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
            const Pt &p = g.pre[a], &q = g.pre[b];
            return p.y != q.y ? p.y < q.y : p.x < q.x;  // raster order
        });
    }
    std::vector<uint32_t> pos(n);
    for (size_t i = 0; i < n; i++)
        pos[order[i]] = (uint32_t)i;

    uint32_t style = r.below(6);  // 0 bulk all, 1 no hint, 2 prev hint, 3 locate, 4 far, 5 mixed
    bool constraints_last = r.chance(0.3);
    // constraint k becomes ready after point max(pos); pick its slot
    std::vector<std::vector<size_t>> at(n + 1);
    for (size_t k = 0; k < g.con.size(); k++) {
        uint32_t ready = std::max(pos[g.con[k].first], pos[g.con[k].second]) + 1;
        uint32_t slot = constraints_last ? (uint32_t)n : ready + r.below((uint32_t)(n - ready + 1));
        at[slot].push_back(k);
    }
    auto emit_constraints = [&](size_t slot) {
        for (size_t k : at[slot]) {
            Op op;
            op.kind = OP_CONSTRAINT;
            op.a = pos[g.con[k].first];
            op.b = pos[g.con[k].second];
            op.k = 0;
            c.ops.push_back(op);
        }
    };
    size_t i = 0;
    emit_constraints(0);
    while (i < n) {
        bool bulk = style == 0 || (style == 5 && r.chance(0.4));
        if (bulk) {
            // a bulk chunk runs until the next constraint slot (or a random cut)
            size_t end = i + 1;
            size_t limit = style == 0 ? n : i + 1 + r.below((uint32_t)(n - i));
            while (end < limit && at[end].empty())
                end++;
            Op op;
            op.kind = OP_BULK;
            op.a = op.b = op.k = 0;
            for (size_t j = i; j < end; j++)
                op.pts.push_back(g.pre[order[j]]);
            c.ops.push_back(op);
            for (size_t j = i + 1; j <= end; j++)
                emit_constraints(j);
            i = end;
        } else {
            uint32_t mode = style == 5 ? 9 : style - 1;
            c.ops.push_back(point_op(r, g.pre[order[i]], mode));
            i++;
            emit_constraints(i);
        }
    }
    // late points: on constraints, duplicates
    if (!g.post.empty()) {
        if (r.chance(0.25)) {
            Op op;
            op.kind = OP_BULK;
            op.a = op.b = op.k = 0;
            op.pts = g.post;
            c.ops.push_back(op);
        } else {
            for (const Pt &p : g.post)
                c.ops.push_back(point_op(r, p, style == 0 ? 9 : style == 5 ? 9 : style - 1));
        }
    }
    return c;
}

static uint64_t case_seed(uint64_t base, size_t index)
{
    Rng r(base ^ (0xD1B54A32D192ED03ull * (uint64_t)(index + 1)));
    return r.next();
}

static Case without_constraints(const Case &c)
{
    Case r = c;
    r.ops.clear();
    for (const Op &op : c.ops)
        if (op.kind != OP_CONSTRAINT)
            r.ops.push_back(op);
    return r;
}

static bool g_all_medium = false;

static Case generate(uint64_t base, size_t index)
{
    uint64_t seed = case_seed(base, index);
    Rng r(seed);
    Gen g;
    bool medium = g_all_medium || index % 29 == 7;  // about 3.4 % of the cases are medium-sized
    generators[index % n_generators](r, g, medium);
    return schedule(r, g, seed, index);
}

// --------------------------------------------------------------- crashes

// A crash of the library in the in-process loop would lose the case: keep
// its text ready and print it from the signal handler (write(2) only).
static std::string g_current_text;
static volatile sig_atomic_t g_in_case = 0;

static void crash_handler(int sig)
{
    if (g_in_case) {
        const char *m = "\ncgal_xcheck: the library crashed or hung in this case "
                        "(run it with --case FILE, or --index I --shrink):\n";
        ssize_t k = write(2, m, strlen(m));
        k = write(2, g_current_text.data(), g_current_text.size());
        (void)k;
    }
    signal(sig, SIG_DFL);
    raise(sig);
}

static void install_crash_handler()
{
    int sigs[] = {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT, SIGALRM};
    for (int s : sigs)
        signal(s, crash_handler);
}

// -------------------------------------------------------------------- main

static void usage(FILE *f)
{
    fprintf(f,
            "usage: cgal_xcheck [options]\n"
            "  (no options)      run the generated cases (default 10000) and print\n"
            "                    'N passed, N failed'; failures are shrunk and printed\n"
            "  --count N         number of generated cases\n"
            "  --first I         start at case index I\n"
            "  --seed S          base seed (default 0x1234)\n"
            "  --index I         run only generated case I (with -v: print it)\n"
            "  --dump I          print generated case I as a case file and exit\n"
            "  --case FILE       run one case from a text file (format as printed)\n"
            "  --shrink          with --index/--case: shrink a failing case\n"
            "  --validate-each   erd_cdt_validate after every operation (default: small cases)\n"
            "  --skip-constraints  drop the constraint operations of generated cases (to\n"
            "                    look at point insertion alone)\n"
            "  --medium          make every generated case medium-sized (slow; a scale probe)\n"
            "  --max-fail N      stop shrinking/printing after N failures (default 10)\n"
            "  -v                verbose: one line per case\n"
            "case file format: 'domain W H', then lines 'point X Y', 'point-hint-prev X Y',\n"
            "'point-hint-locate X Y', 'point-hint-far X Y K', 'bulk N' + N lines 'X Y',\n"
            "'constraint I J' (I, J: point numbers in order of appearance); '#' comments.\n");
}

static bool parse_u64(const char *s, uint64_t *out)
{
    char *end;
    errno = 0;
    unsigned long long v = strtoull(s, &end, 0);
    if (errno != 0 || end == s || *end != '\0')
        return false;
    *out = v;
    return true;
}

static void report_failure(const Case &c, const Outcome &o, const Run_options &ro, bool do_shrink)
{
    printf("FAIL %s\n  %s: %s\n", c.name.c_str(), o.kind.c_str(), o.detail.c_str());
    if (do_shrink) {
        size_t runs = 0;
        Case m = shrink(c, o, ro, 3000, &runs);
        Outcome mo = run_case_isolated(m, ro, 60);
        printf("  minimal reproducer (%zu ops, %zu points; %zu shrink runs): %s: %s\n", m.ops.size(),
               case_point_count(m), runs, mo.kind.c_str(), mo.detail.c_str());
        m.name = "reproducer of " + c.name + ": " + o.kind;
        printf("----8<---- save as a file and run: cgal_xcheck --case FILE\n%s----8<----\n", case_text(m).c_str());
    } else {
        printf("----8<----\n%s----8<----\n", case_text(c).c_str());
    }
    fflush(stdout);
}

}  // namespace

int main(int argc, char **argv)
{
    uint64_t count = 10000, first = 0, seed = 0x1234, max_fail = 10;
    int64_t index = -1, dump = -1;
    const char *case_file = nullptr;
    bool do_shrink = false, force_validate = false, skip_constraints = false;
    Run_options ro;
    for (int i = 1; i < argc; i++) {
        std::string a = argv[i];
        uint64_t v = 0;
        auto need = [&](uint64_t *dst) {
            if (i + 1 >= argc || !parse_u64(argv[i + 1], dst)) {
                fprintf(stderr, "cgal_xcheck: %s needs a number\n", a.c_str());
                exit(2);
            }
            i++;
        };
        if (a == "--help" || a == "-h") { usage(stdout); return 0; }
        else if (a == "--count") need(&count);
        else if (a == "--first") need(&first);
        else if (a == "--seed") need(&seed);
        else if (a == "--max-fail") need(&max_fail);
        else if (a == "--index") { need(&v); index = (int64_t)v; }
        else if (a == "--dump") { need(&v); dump = (int64_t)v; }
        else if (a == "--case") {
            if (i + 1 >= argc) { fprintf(stderr, "cgal_xcheck: --case needs a file\n"); return 2; }
            case_file = argv[++i];
        }
        else if (a == "--shrink") do_shrink = true;
        else if (a == "--validate-each") force_validate = true;
        else if (a == "--skip-constraints") skip_constraints = true;
        else if (a == "--medium") g_all_medium = true;
        else if (a == "-v") ro.verbose = true;
        else { fprintf(stderr, "cgal_xcheck: unknown option %s\n", a.c_str()); usage(stderr); return 2; }
    }
    if (dump >= 0) {
        Case c = generate(seed, (size_t)dump);
        fputs(case_text(skip_constraints ? without_constraints(c) : c).c_str(), stdout);
        return 0;
    }
    if (case_file || index >= 0) {
        Case c;
        if (case_file) {
            std::ifstream in(case_file);
            std::string err;
            if (!in || !parse_case(in, c, err)) {
                fprintf(stderr, "cgal_xcheck: %s: %s\n", case_file, in ? err.c_str() : strerror(errno));
                return 2;
            }
            c.name = std::string("file ") + case_file;
        } else {
            c = generate(seed, (size_t)index);
            if (skip_constraints)
                c = without_constraints(c);
            if (ro.verbose)
                fputs(case_text(c).c_str(), stdout);
        }
        ro.validate_each = true;
        std::string summary;
        Outcome o = do_shrink ? run_case_isolated(c, ro, 120) : run_case(c, ro, &summary);
        if (o.ok()) {
            printf("PASS %s: %s\n1 passed, 0 failed\n", c.name.c_str(), summary.c_str());
            return 0;
        }
        report_failure(c, o, ro, do_shrink);
        printf("0 passed, 1 failed\n");
        return 1;
    }

    install_crash_handler();
    uint64_t passed = 0, failed = 0;
    std::map<std::string, std::array<uint64_t, 6>> per_cat;  // cases, vertices, triangles, constrained, constraints, refused
    std::vector<std::string> kinds;
    for (uint64_t k = first; k < first + count; k++) {
        Case c = generate(seed, (size_t)k);
        if (skip_constraints)
            c = without_constraints(c);
        Run_options rk = ro;
        rk.validate_each = force_validate || case_point_count(c) <= 150;
        g_current_text = case_text(c);
        g_in_case = 1;
        alarm(120);
        std::string summary;
        Case_stats cs;
        Outcome o = run_case(c, rk, &summary, &cs);
        alarm(0);
        g_in_case = 0;
        if (o.ok()) {
            passed++;
            std::array<uint64_t, 6> &pc = per_cat[c.category];
            pc[0]++;
            pc[1] += cs.vertices;
            pc[2] += cs.triangles;
            pc[3] += cs.constrained;
            pc[4] += cs.constraints;
            pc[5] += cs.refused;
            if (ro.verbose)
                printf("ok   %s: %s\n", c.name.c_str(), summary.c_str());
        } else {
            failed++;
            kinds.push_back(o.kind);
            if (failed <= max_fail)
                report_failure(c, o, rk, true);
            else
                printf("FAIL %s: %s (not shrunk: over --max-fail)\n", c.name.c_str(), o.kind.c_str());
        }
        if (ro.verbose)
            fflush(stdout);
    }
    printf("%-44s %7s %9s %9s %9s %8s %8s\n", "passed cases by generator", "cases", "vertices", "triangles",
           "c-edges", "constr", "refused");
    for (const auto &kv : per_cat)
        printf("%-44s %7llu %9llu %9llu %9llu %8llu %8llu\n", kv.first.c_str(), (unsigned long long)kv.second[0],
               (unsigned long long)kv.second[1], (unsigned long long)kv.second[2], (unsigned long long)kv.second[3],
               (unsigned long long)kv.second[4], (unsigned long long)kv.second[5]);
    if (failed) {
        std::sort(kinds.begin(), kinds.end());
        printf("failure kinds:");
        for (size_t i = 0; i < kinds.size();) {
            size_t j = i;
            while (j < kinds.size() && kinds[j] == kinds[i])
                j++;
            printf(" %s x%zu", kinds[i].c_str(), j - i);
            i = j;
        }
        printf("\n");
    }
    printf("%llu passed, %llu failed\n", (unsigned long long)passed, (unsigned long long)failed);
    return failed ? 1 : 0;
}
