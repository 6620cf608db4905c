//! Benchmarks of the engine on the paper's cases (one `run` of
//! Case II, 8 s at 1 ms).

use bridgebump::paper;
use bridgebump::solver::{Block, Observer, Sample, simulate};

fn main() {
    divan::main();
}

/// What a metrics run keeps of each sample: the rider acceleration and the
/// tire-force extremes.
struct Sink {
    rider: Vec<f64>,
    extremes: [f64; 4],
}

impl Sink {
    fn take(&mut self, out: &[f64]) {
        self.rider.push(out[0]);
        for (i, &f) in out[1..].iter().enumerate() {
            self.extremes[2 * i] = self.extremes[2 * i].max(f);
            self.extremes[2 * i + 1] = self.extremes[2 * i + 1].min(f);
        }
    }
}

impl Observer for Sink {
    fn sample(&mut self, s: &Sample<'_>) {
        self.take(s.out);
    }
    fn block(&mut self, b: &Block<'_>) {
        for out in b.outs.chunks_exact(b.n_out) {
            self.take(out);
        }
    }
}

/// The solver alone: Case II, 8 s at dt = 1 ms, the rider acceleration of
/// every sample kept and the tire-force extremes tracked.
#[divan::bench]
fn simulate_case_two(bencher: divan::Bencher) {
    let case = paper::case_two_slab().resolve().unwrap();
    let model = case.model().unwrap();
    let drive = case.drive();
    let mut sink = Sink {
        rider: Vec::with_capacity(8001),
        extremes: [0.0; 4],
    };
    bencher.bench_local(|| {
        sink.rider.clear();
        simulate(&model, &drive, &mut sink).unwrap();
        divan::black_box(sink.extremes[0])
    });
}

/// A whole `run` of Case II: simulation, Wk weighting, running RMS/MTVV,
/// vibration frequency (no MSDV).
#[divan::bench]
fn run_case_two_metrics(bencher: divan::Bencher) {
    let case = paper::case_two_slab().resolve().unwrap();
    let drive = case.drive();
    let mut ev = case.evaluator(false).unwrap();
    bencher.bench_local(|| divan::black_box(ev.evaluate(&drive).unwrap().mtvv_m_s2));
}

/// Preparing a model (state spaces and dt exponentials of every configuration).
#[divan::bench]
fn prepare_model(bencher: divan::Bencher) {
    let case = paper::case_one_step().resolve().unwrap();
    bencher.bench_local(|| divan::black_box(case.model().unwrap()));
}

/// A whole `run` under unilateral contact (the default) without a take-off:
/// Case II as in `run_case_two_metrics`, the tires watched for events.
#[divan::bench]
fn run_case_two_unilateral(bencher: divan::Bencher) {
    let mut sc = paper::case_two_slab();
    sc.tire_contact = Some("unilateral".into());
    let case = sc.resolve().unwrap();
    let drive = case.drive();
    let mut ev = case.evaluator(false).unwrap();
    bencher.bench_local(|| divan::black_box(ev.evaluate(&drive).unwrap().mtvv_m_s2));
}

/// A 50 mm step down on a rigid road, 8 s: `contact` = `linear` (the paper's
/// tire, no events) or `unilateral` (the rear wheel hops for 27 ms: one
/// take-off at the joint, one landing located inside a sample interval).
#[divan::bench(args = ["linear", "unilateral"])]
fn run_step_50mm(bencher: divan::Bencher, contact: &str) {
    let mut sc = paper::case_one_step_rigid();
    sc.step_m = Some(0.05);
    sc.duration_s = Some(8.0);
    sc.tire_contact = Some(contact.into());
    let case = sc.resolve().unwrap();
    let drive = case.drive();
    let mut ev = case.evaluator(false).unwrap();
    bencher.bench_local(|| divan::black_box(ev.evaluate(&drive).unwrap().mtvv_m_s2));
}

/// The modal kernel alone (`modal_run::run`): 8 000 steps of Case II with Wk
/// (20 modal states, 4 outputs, the rider and tire rows skipping Wk's
/// registers) in blocks of 256, as the solver runs them under unilateral
/// contact (the octet tables too: eight steps a pass on AVX-512).
#[divan::bench]
fn modal_kernel_8000_steps(bencher: divan::Bencher) {
    use bridgebump::lti::modal::AffineOutputs;
    use bridgebump::lti::modal_run;
    let case = paper::case_two_slab().resolve().unwrap();
    let ev = case.evaluator(false).unwrap();
    let md = ev.model.config(0).modal.as_ref().expect("a modal basis");
    let np = md.basis.np;
    let (a, d) = ([0.1; 4], [1e-3; 4]);
    let ds = vec![1e-6; np];
    let block = 256;
    let mut y = vec![0.0; block * 4 + 8];
    bencher.bench_local(|| {
        let mut zeta = vec![1.0; np];
        let mut s = vec![0.0; np];
        for b in 0..8000_usize.div_ceil(block) {
            let m = (8000 - block * b).min(block);
            let affine = AffineOutputs {
                a: &a,
                d: &d,
                j0: 1.0,
            };
            modal_run::run(modal_run::ModalRun {
                st: &md.step,
                outs: &md.out_z,
                zeta: &mut zeta,
                s: &mut s,
                ds: &ds,
                affine,
                octets: md.octets.as_ref(),
                n_out: 4,
                n_steps: m,
                y: &mut y,
            });
        }
        divan::black_box(y[5])
    });
}
