// urdfgen: one robot's specialised kinematics (ks_kin_ops), straight-line C with the model's constants
// folded: every joint turned so that its axis is z (one ks_sincos per revolute joint, a rotation that
// changes two columns), products by an exact 0 dropped and by +-1 reduced to a sign, Jacobian entries
// weighted as they are written and entries that are always 0 not written at all.
#include "urdfgen.h"

#include <map>
#include <sstream>

namespace urdfgen {

namespace {

// A value of the generated code: the constant c when v is empty, else the C expression v, negated when neg.
struct Sym {
    double c = 0;
    std::string v;
    bool neg = false;
    bool zero() const { return v.empty() && c == 0; }
};

Sym constant(double c) { return Sym{table_float(c), "", false}; }
Sym var(const std::string &v) { return Sym{0, v, false}; }

// c + the sum of k * vars[0] * vars[1] ... over the terms, in the order they were added.
struct Sum {
    struct Term {
        double k;
        std::vector<std::string> vars;
    };
    double c = 0;
    std::vector<Term> terms;

    // adds k * a * b, folding constants: nothing when a factor is 0
    Sum &add(const Sym &a, const Sym &b = constant(1), double k = 1)
    {
        Term t{k, {}};
        for (const Sym *s : {&a, &b}) {
            if (s->v.empty()) {
                t.k *= s->c;
            } else {
                if (s->neg) t.k = -t.k;
                t.vars.push_back(s->v);
            }
        }
        if (t.k == 0) return *this;
        if (t.vars.empty())
            c += t.k;
        else
            terms.push_back(t);
        return *this;
    }
};

std::string expr(const Sym &s) { return s.v.empty() ? c_float(s.c) : (s.neg ? "-" : "") + s.v; }

// The statements of one generated function.
class Code {
public:
    std::ostringstream body;

    // s as a value: a constant, a sign on one variable, or a new local holding the sum
    Sym value(const Sum &s)
    {
        if (s.terms.empty()) return constant(s.c);
        const Sum::Term &t0 = s.terms[0];
        if (s.c == 0 && s.terms.size() == 1 && t0.vars.size() == 1 && (t0.k == 1 || t0.k == -1))
            return Sym{0, t0.vars[0], t0.k < 0};
        std::string e;
        for (const Sum::Term &t : s.terms) {
            e += t.k < 0 ? (e.empty() ? "-" : " - ") : (e.empty() ? "" : " + ");
            std::string product = std::abs(t.k) == 1 ? "" : c_float(std::abs(t.k));
            for (const std::string &v : t.vars) product += (product.empty() ? "" : " * ") + v;
            e += product;
        }
        if (s.c != 0) e += (s.c < 0 ? " - " : " + ") + c_float(std::abs(s.c));
        auto it = seen_.find(e);  // the same sum twice (two arms on one joint): one local
        if (it == seen_.end()) it = seen_.emplace(e, local("t" + std::to_string(seen_.size()), e)).first;
        return it->second;
    }

    Sym local(const std::string &name, const std::string &e)
    {
        body << "    const float " << name << " = " << e << ";\n";
        return var(name);
    }

    void store(const std::string &lvalue, const Sym &s) { body << "    " << lvalue << " = " << expr(s) << ";\n"; }

private:
    std::map<std::string, Sym> seen_;
};

struct SymFrame {
    Sym r[9], p[3];
};

SymFrame constant_frame(const Eigen::Isometry3d &t)
{
    SymFrame f;
    for (int i = 0; i < 9; i++) f.r[i] = constant(t.linear()(i / 3, i % 3));
    for (int i = 0; i < 3; i++) f.p[i] = constant(t.translation()[i]);
    return f;
}

// a * t: the products in ks_frame_mul's order, so the rounding is the generic path's
SymFrame mul(Code &code, const SymFrame &a, const SymFrame &t)
{
    SymFrame out;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            Sum s;
            for (int l = 0; l < 3; l++) s.add(a.r[3 * i + l], t.r[3 * l + j]);
            out.r[3 * i + j] = code.value(s);
        }
        Sum s;
        for (int l = 0; l < 3; l++) s.add(a.r[3 * i + l], t.p[l]);
        out.p[i] = code.value(s.add(a.p[i]));
    }
    return out;
}

// A rotation that takes z to the unit vector a (the shortest one; a half turn about x for -z).
Eigen::Matrix3d z_to(const Eigen::Vector3d &a)
{
    const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d v = z.cross(a);
    const double s = v.norm(), c = a.z();
    if (s < 1e-12) return c > 0 ? Eigen::Matrix3d::Identity() : Eigen::Matrix3d(Eigen::Vector3d(1, -1, -1).asDiagonal());
    Eigen::Matrix3d k;
    k << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
    return Eigen::Matrix3d::Identity() + k + k * k * ((1 - c) / (s * s));
}

Eigen::Isometry3d rotation(const Eigen::Matrix3d &r)
{
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = r;
    return t;
}

std::string field(const char *what, size_t i, const char *member, int r)
{
    return std::string("k->") + what + "[" + std::to_string(i) + "]" + member + "[" + std::to_string(r) + "]";
}

// Joint frames turned so that each axis is z: frame_j C_j, with C_j taking z to the model's axis.
struct TurnedFk {
    std::vector<SymFrame> joint, ee;
    std::string code;
};

TurnedFk fk_code(const GenModel &m)
{
    Code code;
    TurnedFk fk;
    std::vector<Eigen::Matrix3d> turn;
    const SymFrame base = constant_frame(Eigen::Isometry3d::Identity());
    for (size_t j = 0; j < m.joints.size(); j++) {
        const GenJoint &g = m.joints[j];
        turn.push_back(z_to(g.axis));
        const Eigen::Matrix3d parent_turn = g.parent < 0 ? Eigen::Matrix3d::Identity() : turn[size_t(g.parent)];
        const SymFrame &parent = g.parent < 0 ? base : fk.joint[size_t(g.parent)];
        SymFrame f = mul(code, parent, constant_frame(rotation(parent_turn.transpose()) * g.origin * rotation(turn[j])));
        SymFrame out = f;
        const std::string q = "theta[" + std::to_string(j) + "]";
        if (g.prismatic) {
            for (int i = 0; i < 3; i++) out.p[i] = code.value(Sum().add(f.r[3 * i + 2], var(q)).add(f.p[i]));
        } else {
            const std::string sc = "sc" + std::to_string(j);
            code.body << "    const ks_sin_cos " << sc << " = ks_sincos(" << q << ");\n";
            const Sym c = var(sc + ".c"), s = var(sc + ".s");
            for (int i = 0; i < 3; i++) {
                out.r[3 * i] = code.value(Sum().add(f.r[3 * i], c).add(f.r[3 * i + 1], s));
                out.r[3 * i + 1] = code.value(Sum().add(f.r[3 * i], s, -1).add(f.r[3 * i + 1], c));
            }
        }
        for (int i = 0; i < 9; i++) code.store(field("joint", j, ".r", i), out.r[i]);
        for (int i = 0; i < 3; i++) code.store(field("joint", j, ".p", i), out.p[i]);
        for (int i = 0; i < 3; i++) code.store(field("axis", j, "", i), out.r[3 * i + 2]);
        fk.joint.push_back(out);
    }
    for (size_t i = 0; i < m.ees.size(); i++) {
        const GenEe &e = m.ees[i];
        const Eigen::Matrix3d parent_turn = e.parent < 0 ? Eigen::Matrix3d::Identity() : turn[size_t(e.parent)];
        const SymFrame &parent = e.parent < 0 ? base : fk.joint[size_t(e.parent)];
        SymFrame f = mul(code, parent, constant_frame(rotation(parent_turn.transpose()) * e.offset));
        for (int r = 0; r < 9; r++) code.store(field("ee", i, ".r", r), f.r[r]);
        for (int r = 0; r < 3; r++) code.store(field("ee", i, ".p", r), f.p[r]);
        fk.ee.push_back(f);
    }
    fk.code = code.body.str();
    return fk;
}

// The task Jacobian from a ks_kin: what the FK knows to be constant (a planar robot's axes, its zero
// heights) is folded, the rest read from k once.
std::string jacobian_code(const GenModel &m, const TurnedFk &fk)
{
    Code code;
    std::map<std::string, Sym> loaded;
    auto read = [&](const Sym &known, const std::string &lvalue) {
        if (known.v.empty()) return known;
        auto it = loaded.find(lvalue);
        if (it == loaded.end()) it = loaded.emplace(lvalue, code.local("k" + std::to_string(loaded.size()), lvalue)).first;
        return it->second;
    };
    const int b = m.task_dim;
    const int rows[6] = {0, 1, b == 3 ? 5 : 2, 3, 4, 5};  // ks_task_rows
    const Sym inv_len = var("inv_len");
    bool weighted = false;
    for (size_t i = 0; i < m.ees.size(); i++)
        for (int j = m.ees[i].parent; j >= 0; j = m.joints[size_t(j)].parent) {
            const SymFrame &jf = fk.joint[size_t(j)];
            Sym z[3], d[3];
            bool have_d[3] = {false, false, false};
            for (int r = 0; r < 3; r++) z[r] = read(jf.r[3 * r + 2], field("axis", size_t(j), "", r));
            auto dist = [&](int r) {  // EE origin less joint origin, row r
                if (!have_d[r]) {
                    Sym pe = read(fk.ee[i].p[r], field("ee", i, ".p", r));
                    Sym pj = read(jf.p[r], field("joint", size_t(j), ".p", r));
                    d[r] = code.value(Sum().add(pe).add(pj, constant(1), -1));
                    have_d[r] = true;
                }
                return d[r];
            };
            for (int r = 0; r < b; r++) {
                const int row = rows[r];
                Sym entry;
                if (row >= 3) {
                    entry = m.joints[size_t(j)].prismatic ? constant(0) : z[row - 3];
                } else if (m.joints[size_t(j)].prismatic) {
                    entry = z[row];
                } else {  // (z x d)[row] = z[a] d[c] - z[c] d[a]
                    const int a = (row + 1) % 3, c = (row + 2) % 3;
                    Sum lin;
                    if (!z[a].zero()) lin.add(z[a], dist(c));
                    if (!z[c].zero()) lin.add(z[c], dist(a), -1);
                    entry = code.value(lin);
                }
                if (row < 3 && !entry.zero()) {
                    entry = code.value(Sum().add(entry, inv_len));
                    weighted = true;
                }
                if (!entry.zero())
                    code.store("jw[" + std::to_string(i * size_t(b) + size_t(r)) + "][" + std::to_string(j) + "]", entry);
            }
        }
    std::string unused = (loaded.empty() ? "    (void)k;\n" : "") + std::string(weighted ? "" : "    (void)inv_len;\n");
    return unused + code.body.str();
}

}  // namespace

std::string kin_to_c(const GenModel &m, const std::string &ops)
{
    const TurnedFk fk = fk_code(m);
    std::ostringstream o;
    o << "/* Forward kinematics (ks_kin_ops.fk): each joint frame turned so that its axis is z. */\n"
      << "static void fk(const float *theta, ks_kin *k)\n{\n"
      << fk.code << "}\n\n"
      << "/* Weighted stacked task Jacobian (ks_kin_ops.task_jacobian): entries that are always 0 are left to the caller. */\n"
      << "static void task_jacobian(const ks_kin *k, float inv_len, float jw[][KS_MAX_JOINTS])\n{\n"
      << jacobian_code(m, fk) << "}\n\n"
      << "static const ks_kin_ops " << ops << " = {.fk = fk, .task_jacobian = task_jacobian};\n\n";
    return o.str();
}

}  // namespace urdfgen
