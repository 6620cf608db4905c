//! A fleet's allowable (docs/model.md §9): 10 000 crossings of the
//! five-dof truck on the paper's 10 m slab, speeds normal 90 ± 12 km/h
//! (50–130 km/h), on the machine's cores (two here) — with the speed alone
//! varying (`speed`: each worker reuses its vehicle), and with the body mass
//! varying too (`speed_and_mass`: the vehicle's model rebuilt each crossing).
//! Target (issue "Fleets"): ≤ 5 s.

use bridgebump::design::Criteria;
use bridgebump::fleet::Fleet;
use bridgebump::fleet::run::fleet_allowable;
use bridgebump::scenario::Scenario;

fn main() {
    divan::main();
}

const FLEET: &str = "samples = 10000\nseed = 1\n[speed]\ndistribution = \"normal\"\nmean = \"90km/h\"\nsd = \"12km/h\"\nmin = \"50km/h\"\nmax = \"130km/h\"\n[[vehicles]]\npreset = \"five-dof\"\n";

#[divan::bench(args = ["speed", "speed_and_mass"], sample_count = 3, sample_size = 1)]
fn crossings_10000_five_dof_slab(bencher: divan::Bencher, vary: &str) {
    let case = Scenario {
        approach: Some("slab".into()),
        slab_length_m: Some(10.0),
        ..Default::default()
    }
    .resolve()
    .unwrap();
    let text = match vary {
        "speed" => FLEET.to_string(),
        _ => format!("{FLEET}[vehicles.vary]\nm = {{ distribution = \"normal\", cov = 0.1 }}\n"),
    };
    let fleet = Fleet::from_toml_str(&text, &case.preset_params()).unwrap();
    let cr = Criteria::default();
    bencher.bench_local(|| {
        fleet_allowable(&fleet, &case, &cr, 95.0, None)
            .unwrap()
            .answer_m
    });
}
