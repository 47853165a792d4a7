#include "rct/sim/fixed_nvector.hpp"

#include <cmath>
#include <new>

namespace rct {

namespace {

// The operations on a vector of N doubles, N = 2 n for an arm of n joints: each count its own
// instance, so that every loop has its length at compile time.
template <int N>
struct FixedVector {
  // data points at storage, or elsewhere after N_VSetArrayPointer, or nowhere for a vector cloned
  // empty.
  struct Content {
    double* data;
    alignas(16) double storage[N];
  };

  static double* d(N_Vector v) { return static_cast<Content*>(v->content)->data; }

  static N_Vector_ID get_id(N_Vector) { return SUNDIALS_NVEC_CUSTOM; }
  static sunindextype get_length(N_Vector) { return N; }
  static double* get_array(N_Vector v) { return d(v); }
  static void set_array(double* data, N_Vector v) {
    static_cast<Content*>(v->content)->data = data;
  }
  static void space(N_Vector, sunindextype* lrw, sunindextype* liw) {
    *lrw = N;
    *liw = 1;
  }

  static void destroy(N_Vector v) {
    if (!v) return;
    delete static_cast<Content*>(v->content);
    v->content = nullptr;
    N_VFreeEmpty(v);
  }

  // Gives the empty vector v its content (its own N doubles, or none); frees v and returns null
  // when out of memory.
  static N_Vector attach_content(N_Vector v, bool with_data) {
    Content* c = new (std::nothrow) Content;
    if (!c) {
      N_VFreeEmpty(v);
      return nullptr;
    }
    c->data = with_data ? c->storage : nullptr;
    v->content = c;
    return v;
  }

  static N_Vector clone_with(N_Vector w, bool with_data) {
    N_Vector v = N_VNewEmpty(w->sunctx);
    if (!v) return nullptr;
    if (N_VCopyOps(w, v) != 0) {
      N_VFreeEmpty(v);
      return nullptr;
    }
    return attach_content(v, with_data);
  }
  static N_Vector clone(N_Vector w) { return clone_with(w, true); }
  static N_Vector clone_empty(N_Vector w) { return clone_with(w, false); }

  // z = a x + b y, with the serial vector's special cases where their rounding differs from it:
  // a == b is a (x + y) and a == -b is a (x - y), unless a is 1 or -1 (then every case it has,
  // y + a x, x - y, a x + y, a x - y, rounds as a x + b y).
  static void linear_sum(double a, N_Vector x, double b, N_Vector y, N_Vector z) {
    const double *xd = d(x), *yd = d(y);
    double* zd = d(z);
    const bool unit = a == 1.0 || a == -1.0 || b == 1.0 || b == -1.0;
    if (!unit && a == b) {
      for (int i = 0; i < N; ++i) zd[i] = a * (xd[i] + yd[i]);
    } else if (!unit && a == -b) {
      for (int i = 0; i < N; ++i) zd[i] = a * (xd[i] - yd[i]);
    } else {
      for (int i = 0; i < N; ++i) zd[i] = (a * xd[i]) + (b * yd[i]);
    }
  }

  static void constant(double c, N_Vector z) {
    double* zd = d(z);
    for (int i = 0; i < N; ++i) zd[i] = c;
  }
  static void prod(N_Vector x, N_Vector y, N_Vector z) {
    const double *xd = d(x), *yd = d(y);
    double* zd = d(z);
    for (int i = 0; i < N; ++i) zd[i] = xd[i] * yd[i];
  }
  static void div(N_Vector x, N_Vector y, N_Vector z) {
    const double *xd = d(x), *yd = d(y);
    double* zd = d(z);
    for (int i = 0; i < N; ++i) zd[i] = xd[i] / yd[i];
  }
  // Copy, negation and c x all round as c x.
  static void scale(double c, N_Vector x, N_Vector z) {
    const double* xd = d(x);
    double* zd = d(z);
    for (int i = 0; i < N; ++i) zd[i] = c * xd[i];
  }
  static void absolute(N_Vector x, N_Vector z) {
    const double* xd = d(x);
    double* zd = d(z);
    for (int i = 0; i < N; ++i) zd[i] = std::abs(xd[i]);
  }
  static void inverse(N_Vector x, N_Vector z) {
    const double* xd = d(x);
    double* zd = d(z);
    for (int i = 0; i < N; ++i) zd[i] = 1.0 / xd[i];
  }
  static void add_constant(N_Vector x, double b, N_Vector z) {
    const double* xd = d(x);
    double* zd = d(z);
    for (int i = 0; i < N; ++i) zd[i] = xd[i] + b;
  }
  static double dot(N_Vector x, N_Vector y) {
    const double *xd = d(x), *yd = d(y);
    double sum = 0.0;
    for (int i = 0; i < N; ++i) sum += xd[i] * yd[i];
    return sum;
  }
  static double max_norm(N_Vector x) {
    const double* xd = d(x);
    double m = 0.0;
    for (int i = 0; i < N; ++i)
      if (std::abs(xd[i]) > m) m = std::abs(xd[i]);
    return m;
  }
  static double weighted_square_sum(N_Vector x, N_Vector w) {
    const double *xd = d(x), *wd = d(w);
    double sum = 0.0;
    for (int i = 0; i < N; ++i) {
      const double p = xd[i] * wd[i];
      sum += p * p;
    }
    return sum;
  }
  // SUNRsqrt: 0 for a sum that is not positive.
  static double root(double x) { return x <= 0.0 ? 0.0 : std::sqrt(x); }
  static double wrms_norm(N_Vector x, N_Vector w) { return root(weighted_square_sum(x, w) / N); }
  static double weighted_square_sum_mask(N_Vector x, N_Vector w, N_Vector id) {
    const double *xd = d(x), *wd = d(w), *idd = d(id);
    double sum = 0.0;
    for (int i = 0; i < N; ++i)
      if (idd[i] > 0.0) {
        const double p = xd[i] * wd[i];
        sum += p * p;
      }
    return sum;
  }
  static double wrms_norm_mask(N_Vector x, N_Vector w, N_Vector id) {
    return root(weighted_square_sum_mask(x, w, id) / N);
  }
  static double minimum(N_Vector x) {
    const double* xd = d(x);
    double m = xd[0];
    for (int i = 1; i < N; ++i)
      if (xd[i] < m) m = xd[i];
    return m;
  }
  static double wl2_norm(N_Vector x, N_Vector w) { return root(weighted_square_sum(x, w)); }
  static double l1_norm(N_Vector x) {
    const double* xd = d(x);
    double sum = 0.0;
    for (int i = 0; i < N; ++i) sum += std::abs(xd[i]);
    return sum;
  }
  static void compare(double c, N_Vector x, N_Vector z) {
    const double* xd = d(x);
    double* zd = d(z);
    for (int i = 0; i < N; ++i) zd[i] = std::abs(xd[i]) >= c ? 1.0 : 0.0;
  }
  static sunbooleantype inverse_test(N_Vector x, N_Vector z) {
    const double* xd = d(x);
    double* zd = d(z);
    sunbooleantype none_zero = SUNTRUE;
    for (int i = 0; i < N; ++i) {
      if (xd[i] == 0.0)
        none_zero = SUNFALSE;
      else
        zd[i] = 1.0 / xd[i];
    }
    return none_zero;
  }
  static sunbooleantype constraint_mask(N_Vector c, N_Vector x, N_Vector m) {
    const double *cd = d(c), *xd = d(x);
    double* md = d(m);
    bool violated = false;
    for (int i = 0; i < N; ++i) {
      md[i] = 0.0;
      if (cd[i] == 0.0) continue;
      if ((std::abs(cd[i]) > 1.5 && xd[i] * cd[i] <= 0.0) ||
          (std::abs(cd[i]) > 0.5 && xd[i] * cd[i] < 0.0)) {
        md[i] = 1.0;
        violated = true;
      }
    }
    return violated ? SUNFALSE : SUNTRUE;
  }
  static double min_quotient(N_Vector num, N_Vector denom) {
    const double *nd = d(num), *dd = d(denom);
    bool first = true;
    double m = SUN_BIG_REAL;
    for (int i = 0; i < N; ++i) {
      if (dd[i] == 0.0) continue;
      if (first) {
        m = nd[i] / dd[i];
        first = false;
      } else {
        const double q = nd[i] / dd[i];
        m = m < q ? m : q;  // SUNMIN(m, q): q on a tie or when either is NaN
      }
    }
    return m;
  }

  // --- fused and vector-array operations: the serial vector's, loop for loop (outer over the
  // vectors, inner over the elements), so that aliased arguments read what it reads.

  static int linear_combination(int nvec, double* c, N_Vector* X, N_Vector z) {
    if (nvec < 1) return -1;
    if (nvec == 1) {
      scale(c[0], X[0], z);
      return 0;
    }
    if (nvec == 2) {
      linear_sum(c[0], X[0], c[1], X[1], z);
      return 0;
    }
    double* zd = d(z);
    if (X[0] == z && c[0] == 1.0) {
      // z += c[i] X[i]
    } else if (X[0] == z) {
      for (int j = 0; j < N; ++j) zd[j] *= c[0];
    } else {
      const double* xd = d(X[0]);
      for (int j = 0; j < N; ++j) zd[j] = c[0] * xd[j];
    }
    for (int i = 1; i < nvec; ++i) {
      const double* xd = d(X[i]);
      for (int j = 0; j < N; ++j) zd[j] += c[i] * xd[j];
    }
    return 0;
  }

  static int scale_add_multi(int nvec, double* a, N_Vector x, N_Vector* Y, N_Vector* Z) {
    if (nvec < 1) return -1;
    if (nvec == 1) {
      linear_sum(a[0], x, 1.0, Y[0], Z[0]);
      return 0;
    }
    const double* xd = d(x);
    for (int i = 0; i < nvec; ++i) {
      const double* yd = d(Y[i]);
      double* zd = d(Z[i]);
      if (Y == Z) {
        for (int j = 0; j < N; ++j) zd[j] += a[i] * xd[j];
      } else {
        for (int j = 0; j < N; ++j) zd[j] = a[i] * xd[j] + yd[j];
      }
    }
    return 0;
  }

  static int dot_prod_multi(int nvec, N_Vector x, N_Vector* Y, double* dots) {
    if (nvec < 1) return -1;
    const double* xd = d(x);
    for (int i = 0; i < nvec; ++i) {
      const double* yd = d(Y[i]);
      dots[i] = 0.0;
      for (int j = 0; j < N; ++j) dots[i] += xd[j] * yd[j];
    }
    return 0;
  }

  static int scale_vector_array(int nvec, double* c, N_Vector* X, N_Vector* Z) {
    if (nvec < 1) return -1;
    if (nvec == 1) {
      scale(c[0], X[0], Z[0]);
      return 0;
    }
    for (int i = 0; i < nvec; ++i) {
      const double* xd = d(X[i]);
      double* zd = d(Z[i]);
      if (X == Z) {
        for (int j = 0; j < N; ++j) zd[j] *= c[i];
      } else {
        for (int j = 0; j < N; ++j) zd[j] = c[i] * xd[j];
      }
    }
    return 0;
  }

  static int const_vector_array(int nvec, double c, N_Vector* Z) {
    if (nvec < 1) return -1;
    for (int i = 0; i < nvec; ++i) constant(c, Z[i]);
    return 0;
  }

  static N_Vector make(SUNContext ctx) {
    N_Vector v = N_VNewEmpty(ctx);
    if (!v) return nullptr;
    N_Vector_Ops o = v->ops;
    o->nvgetvectorid = get_id;
    o->nvclone = clone;
    o->nvcloneempty = clone_empty;
    o->nvdestroy = destroy;
    o->nvspace = space;
    o->nvgetarraypointer = get_array;
    o->nvsetarraypointer = set_array;
    o->nvgetlength = get_length;
    o->nvgetlocallength = get_length;
    o->nvlinearsum = linear_sum;
    o->nvconst = constant;
    o->nvprod = prod;
    o->nvdiv = div;
    o->nvscale = scale;
    o->nvabs = absolute;
    o->nvinv = inverse;
    o->nvaddconst = add_constant;
    o->nvdotprod = dot;
    o->nvmaxnorm = max_norm;
    o->nvwrmsnorm = wrms_norm;
    o->nvwrmsnormmask = wrms_norm_mask;
    o->nvmin = minimum;
    o->nvwl2norm = wl2_norm;
    o->nvl1norm = l1_norm;
    o->nvcompare = compare;
    o->nvinvtest = inverse_test;
    o->nvconstrmask = constraint_mask;
    o->nvminquotient = min_quotient;
    o->nvlinearcombination = linear_combination;
    o->nvscaleaddmulti = scale_add_multi;
    o->nvdotprodmulti = dot_prod_multi;
    o->nvscalevectorarray = scale_vector_array;
    o->nvconstvectorarray = const_vector_array;
    o->nvdotprodlocal = dot;
    o->nvmaxnormlocal = max_norm;
    o->nvminlocal = minimum;
    o->nvl1normlocal = l1_norm;
    o->nvinvtestlocal = inverse_test;
    o->nvconstrmasklocal = constraint_mask;
    o->nvminquotientlocal = min_quotient;
    o->nvwsqrsumlocal = weighted_square_sum;
    o->nvwsqrsummasklocal = weighted_square_sum_mask;
    o->nvdotprodmultilocal = dot_prod_multi;
    return attach_content(v, true);
  }
};

}  // namespace

N_Vector new_fixed_vector(SUNContext ctx, int length) {
  switch (length) {
    case 4:
      return FixedVector<4>::make(ctx);
    case 6:
      return FixedVector<6>::make(ctx);
    case 8:
      return FixedVector<8>::make(ctx);
    case 10:
      return FixedVector<10>::make(ctx);
    case 12:
      return FixedVector<12>::make(ctx);
    case 14:
      return FixedVector<14>::make(ctx);
    default:
      return nullptr;
  }
}

}  // namespace rct
