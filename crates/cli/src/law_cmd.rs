//! `gtt law`: a tracking law on JSON lines (every term of the moving-path
//! law, or any registered law's command with `--law`). Golden vectors for
//! anyone porting a law; the evaluation is `gtt_sim::ground::law_lines`.

use std::io::{BufRead, Write};

use gtt_sim::ground::law_lines;

use crate::exit;

pub const HELP: &str = "Input: one JSON object per line with the numeric fields
  x_m y_m course_rad airspeed_mps wind_n_mps wind_e_mps
  target_n_m target_e_m target_vn_mps target_ve_mps target_accel_mps2 target_course_rate_rps
  radius_m g1 g2 bank_limit_rad
and direction (\"cw\" | \"ccw\"); optional ground_speed (\"seed\" | \"wind-triangle\", default \"seed\")
and turn (\"seed\" | \"heading-rate\", default \"seed\").
x_m and y_m are the UAV's north and east position.

Output: one JSON object per good line, with its input line number and
  psi_sf_rad y1_m psibar_rad psibar_d_rad psi_tilde_rad sdot_mps p gamma
  psidot_cmd_rps bank_cmd_rad ground_speed_mps guard
A bad line (not UTF-8, not JSON, a field missing, unknown or given twice, a
value outside the law's numeric domain, which names every such field) gets an
error on stderr naming its line and field; the other lines still run, no
output value is ever non-finite, and the exit code is 1 if any line failed.

Example:
  echo '{\"x_m\":-500,\"y_m\":0,\"course_rad\":0,\"airspeed_mps\":18,\"wind_n_mps\":0,\"wind_e_mps\":0,\"target_n_m\":0,\"target_e_m\":0,\"target_vn_mps\":0,\"target_ve_mps\":0,\"target_accel_mps2\":0,\"target_course_rate_rps\":0,\"radius_m\":200,\"direction\":\"cw\",\"g1\":0.25,\"g2\":3e-5,\"bank_limit_rad\":0.4363}' | gtt law

With --law NAME: the law a script names law = NAME under [guidance] (one of
moving-path, lgvf, orbit, npfg, npfg-moving, l1, l1-moving). Input: the state
fields above, beside the fields the script's [guidance] table would hold:
radius_m (required), direction (default \"cw\"), bank_limit_deg (default 25)
and the law's own (moving-path: g1 g2 ground_speed turn; lgvf: k_course_rps;
orbit: k_course_rps k_orbit; npfg, npfg-moving: npfg_period npfg_damping
npfg_lb_period npfg_ub_period npfg_roll_tc npfg_period_sf; l1, l1-moving:
navl1_period navl1_damping),
read and range-checked as a script's are, with the same messages.
Output: one JSON object per good line:
  line psidot_cmd_rps bank_cmd_rad bank_saturated guard

Example:
  echo '{\"x_m\":-500,\"y_m\":0,\"course_rad\":0,\"airspeed_mps\":18,\"wind_n_mps\":0,\"wind_e_mps\":0,\"target_n_m\":0,\"target_e_m\":0,\"target_vn_mps\":0,\"target_ve_mps\":0,\"target_accel_mps2\":0,\"target_course_rate_rps\":0,\"radius_m\":200,\"k_orbit\":2}' | gtt law --law orbit";

/// `gtt law` options.
#[derive(clap::Args)]
pub struct LawArgs {
    /// Evaluate this registered law (moving-path, lgvf, orbit, npfg,
    /// npfg-moving, l1, l1-moving) from its
    /// script fields instead of the moving-path law's every term.
    #[arg(long, value_name = "NAME")]
    pub law: Option<String>,
}

pub fn run(args: LawArgs) -> u8 {
    if let Some(name) = &args.law
        && let Err(e) = law_lines::known_law(name)
    {
        eprintln!("error: --law: {e}");
        return exit::USAGE;
    }
    let stdin = std::io::stdin();
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(stdout.lock());
    let mut failed = 0usize;
    let mut input = stdin.lock();
    let mut bytes = Vec::new();
    let mut line_no = 0usize;
    loop {
        bytes.clear();
        match input.read_until(b'\n', &mut bytes) {
            Ok(0) => break,
            Ok(_) => {}
            Err(e) => {
                eprintln!("stdin line {}: cannot read: {e}", line_no + 1);
                return exit::FAILED;
            }
        }
        line_no += 1;
        // A line that is not UTF-8 is that line's error; the next still run.
        let text = match std::str::from_utf8(&bytes) {
            Ok(t) => t.trim_end_matches(['\n', '\r']),
            Err(e) => {
                failed += 1;
                eprintln!(
                    "stdin line {line_no}: not UTF-8 text (invalid byte at column {})",
                    e.valid_up_to() + 1
                );
                continue;
            }
        };
        if text.trim().is_empty() {
            continue;
        }
        let result = match &args.law {
            None => law_lines::terms_line(line_no, text),
            Some(name) => law_lines::named_line(name, line_no, text),
        };
        match result {
            Ok(json) => {
                if writeln!(out, "{json}").is_err() {
                    return exit::FAILED;
                }
            }
            Err(e) => {
                failed += 1;
                eprintln!("stdin line {line_no}: {e}");
            }
        }
    }
    if out.flush().is_err() {
        return exit::FAILED;
    }
    if failed > 0 { exit::FAILED } else { exit::OK }
}
