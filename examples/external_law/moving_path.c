/*
 * The seed's moving-path law as an external gtt law, in C99.
 *
 *   cc -std=c99 -O2 -o moving_path moving_path.c -lm
 *
 *   [guidance]
 *   law = "external"
 *   command = ["./moving_path"]
 *   params = { g1 = 0.25, g2 = 3e-5 }
 *
 * One JSON line each way per evaluation, after a handshake
 * (docs/schemas/external-law.schema.json). The messages gtt sends have a
 * fixed shape, so the reader here is a small one of its own: it finds a
 * key (quoted, so "n_m" is not the tail of "uav_n_m") within an object
 * and reads the number after it with strtod, which rounds correctly, so
 * every double arrives exactly as gtt holds it; replies print each double
 * with 17 significant digits, which read back exactly.
 *
 * The law is computed as crates/guidance/src/moving_path.rs computes it,
 * operation for operation (-std=c99 keeps the compiler from fusing a
 * multiply and an add, as Rust never does); only the elementary functions
 * come from the C library here and from the `libm` crate in gtt.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define LINE_MAX_BYTES 65536
/* The double nearest pi (Rust's core::f64::consts::PI); strict C99 has no M_PI. */
static const double PI = 3.14159265358979323846;

/* crates/guidance/src/steer.rs, guard_limits. */
static const double OVER_TARGET_FRACTION = 1e-3;
static const double MAX_NORMAL_RATIO = 0.99;
static const double MIN_ONE_PLUS_GAMMA = 0.2;
static const double MIN_GROUND_SPEED_MPS = 1.0;

/* The start of the value of "key" in `s`, or NULL. */
static const char *value_of(const char *s, const char *key) {
    char quoted[64];
    size_t n = strlen(key);
    if (n + 3 > sizeof quoted) return NULL;
    quoted[0] = '"';
    memcpy(quoted + 1, key, n);
    quoted[n + 1] = '"';
    quoted[n + 2] = '\0';
    const char *p = strstr(s, quoted);
    if (!p) return NULL;
    p += n + 2;
    while (*p == ' ') p++;
    if (*p != ':') return NULL;
    p++;
    while (*p == ' ') p++;
    return p;
}

/* The number of "key" in `s`; a missing or non-numeric one fails the law. */
static double number(const char *s, const char *key) {
    const char *p = value_of(s, key);
    char *end = NULL;
    double v = p ? strtod(p, &end) : 0.0;
    if (!p || end == p) {
        fprintf(stderr, "moving_path.c: no number \"%s\" in: %.200s\n", key, s);
        exit(2);
    }
    return v;
}

/* Whether the string value of "key" in `s` is `want`. */
static int string_is(const char *s, const char *key, const char *want) {
    const char *p = value_of(s, key);
    size_t n = strlen(want);
    return p && p[0] == '"' && strncmp(p + 1, want, n) == 0 && p[n + 1] == '"';
}

static double wrap_pi(double a) {
    const double tau = 2.0 * PI;
    a = remainder(a, tau);
    if (a <= -PI) a += tau;
    return a;
}

static double sin_over_x(double x) {
    return fabs(x) < 1e-4 ? 1.0 - x * x / 6.0 : sin(x) / x;
}

static double one_minus_cos_over_x(double x) {
    if (fabs(x) < 1e-8) return 0.5 * x;
    double h = sin(0.5 * x);
    return 2.0 * h * h / x;
}

struct guidance {
    double d, r, g1, g2, bank_limit, gravity;
};

struct reply {
    double bank, psidot;
    int saturated, over_target, outruns, singular, ground_speed;
};

static struct reply law(const struct guidance *g, const char *line) {
    struct reply out = {0};
    const char *tgt = value_of(line, "target");
    if (!tgt) {
        fprintf(stderr, "moving_path.c: no target in: %.200s\n", line);
        exit(2);
    }
    double vx = number(tgt, "vn_mps"), vy = number(tgt, "ve_mps");
    double u0 = number(line, "airspeed_mps");
    double psi = number(line, "course_rad");
    double wn = number(line, "wind_n_mps"), we = number(line, "wind_e_mps");
    double dx = number(line, "uav_n_m") - number(tgt, "n_m");
    double dy = number(line, "uav_e_m") - number(tgt, "e_m");
    double r = g->r, d = g->d;
    double rho_raw = hypot(dx, dy);
    double rho_min = OVER_TARGET_FRACTION * r;
    double lambda, rho;
    if (rho_raw < rho_min) {
        out.over_target = 1;
        lambda = psi;
        rho = rho_min;
    } else {
        lambda = atan2(dy, dx);
        rho = rho_raw;
    }
    double psi_sf = wrap_pi(lambda + d * (PI / 2.0));
    double kappa = d / r;
    double y1 = d * (r - rho_raw);
    double one_minus_kappa_y1 = rho / r;
    double s_sf = sin(psi_sf), c_sf = cos(psi_sf);
    /* The seed's ground speed: V_t = U0 + W_t (Eq. 31-32). */
    double s = sin(psi), c = cos(psi);
    double w_t = wn * c + we * s;
    double w_n = -wn * s + we * c;
    double v_t = u0 + w_t, dvt_dpsi = w_n;
    if (v_t < MIN_GROUND_SPEED_MPS) {
        out.ground_speed = 1;
        v_t = MIN_GROUND_SPEED_MPS;
        dvt_dpsi = 0.0;
    }
    double psibar = wrap_pi(psi - psi_sf);
    double v_n = -vx * s_sf + vy * c_sf;
    double ratio = v_n / v_t;
    if (fabs(ratio) > MAX_NORMAL_RATIO) {
        out.outruns = 1;
        ratio = copysign(MAX_NORMAL_RATIO, ratio);
    }
    double psibar_d = asin(ratio);
    double s_root = sqrt(1.0 - ratio * ratio);
    double v_along = vx * c_sf + vy * s_sf;
    double sdot = (v_t * cos(psibar) - v_along) / one_minus_kappa_y1;
    double psidot_sf = kappa * sdot;
    double speed = hypot(vx, vy);
    double rel = atan2(vy, vx) - psi_sf;
    double rho_prime = -psidot_sf * v_along + speed * number(tgt, "course_rate_rps") * cos(rel) +
                       number(tgt, "speed_rate_mps2") * sin(rel);
    double p_term = rho_prime / (v_t * s_root);
    double gamma = ratio * dvt_dpsi / (v_t * s_root);
    double psi_tilde = wrap_pi(psibar - psibar_d);
    double cc = vx * s_sf - vy * c_sf;
    double denom = 1.0 + gamma;
    if (denom < MIN_ONE_PLUS_GAMMA) {
        out.singular = 1;
        denom = MIN_ONE_PLUS_GAMMA;
    }
    double numer = -g->g1 * psi_tilde + psidot_sf + p_term -
                   g->g2 * y1 * cc * one_minus_cos_over_x(psi_tilde) -
                   g->g2 * v_t * y1 * cos(psibar_d) * sin_over_x(psi_tilde);
    out.psidot = numer / denom;
    /* Eq. 46, the coordinated turn, held to the bank limit. */
    double bank = atan(out.psidot * u0 / g->gravity);
    if (bank > g->bank_limit) {
        bank = g->bank_limit;
        out.saturated = 1;
    } else if (bank < -g->bank_limit) {
        bank = -g->bank_limit;
        out.saturated = 1;
    }
    out.bank = bank;
    return out;
}

static void print_reply(long long seq, const struct reply *r) {
    const char *names[4] = {"over-target", "target-outruns", "gamma-singular", "ground-speed"};
    int set[4] = {r->over_target, r->outruns, r->singular, r->ground_speed};
    printf("{\"type\":\"command\",\"seq\":%lld,\"bank_rad\":%.17g,\"psidot_rps\":%.17g,"
           "\"saturated\":%s,\"guards\":[",
           seq, r->bank, r->psidot, r->saturated ? "true" : "false");
    int first = 1;
    for (int i = 0; i < 4; i++) {
        if (set[i]) {
            printf("%s\"%s\"", first ? "" : ",", names[i]);
            first = 0;
        }
    }
    printf("]}\n");
    fflush(stdout);
}

int main(void) {
    static char line[LINE_MAX_BYTES];
    if (!fgets(line, sizeof line, stdin)) return 1;
    if (!string_is(line, "protocol", "gtt-law") || number(line, "version") != 1.0) {
        printf("{\"type\":\"refuse\",\"reason\":\"this law speaks gtt-law version 1\"}\n");
        fflush(stdout);
        return 1;
    }
    const char *params = value_of(line, "params");
    struct guidance g = {
        string_is(line, "direction", "ccw") ? -1.0 : 1.0,
        number(line, "radius_m"),
        params && value_of(params, "g1") ? number(params, "g1") : 0.25,
        params && value_of(params, "g2") ? number(params, "g2") : 3e-5,
        number(line, "bank_limit_rad"),
        number(line, "gravity_mps2"),
    };
    printf("{\"type\":\"accept\",\"protocol\":\"gtt-law\",\"version\":1,\"name\":\"moving_path.c\"}\n");
    fflush(stdout);
    while (fgets(line, sizeof line, stdin)) {
        if (string_is(line, "type", "bye")) break;
        double seq = number(line, "seq");
        struct reply r = law(&g, line);
        print_reply((long long)seq, &r);
    }
    return 0;
}
