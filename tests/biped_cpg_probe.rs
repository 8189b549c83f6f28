use nepso::cpg::oscillator::measure_free;
use nepso::cpg::MatsuokaConstants;
#[test]
fn probe() {
    let k = MatsuokaConstants::default();
    for tau1 in [0.02, 0.04, 0.1, 0.2, 0.8] {
        for c in [0.01, 0.1, 1.0, 4.7] {
            let r = measure_free(&k, tau1, c, 0.001, 40.0 * tau1.max(0.1));
            println!("tau1 {tau1} c {c}: {:?}", r);
        }
    }
}
