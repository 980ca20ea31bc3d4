use hymas_lab::*;
fn main() {
    let steps = calibrate(
        &hymas_sim::SimConfig::default(),
        &ShootConfig::default(),
        &CalibrationTarget::default(),
        &mut |s| println!("{s:?}"),
    )
    .unwrap();
    println!("best {:?}", steps.last());
}
