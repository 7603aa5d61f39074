//! Print the natural modes of the default train on rigid track.
use monorail_vehicle::{LoadCase, Train, TrainPreset, rigid_track_modes};
fn main() {
    let cars = TrainPreset::embedded("chongqing-line2")
        .unwrap()
        .cars(LoadCase::AW0)
        .unwrap();
    let train = Train::new(cars[..1].to_vec()).unwrap();
    for m in rigid_track_modes(&train, 9.81).unwrap() {
        println!(
            "{:8.3} Hz  {:<28} share {:.2}",
            m.frequency, m.label, m.share
        );
    }
}
