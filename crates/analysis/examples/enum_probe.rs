use analysis::boxes::parse_boxes;
use analysis::enumerate::{enumerate, Options, Spec};
fn main() {
    let a: Vec<String> = std::env::args().collect();
    let boxes = parse_boxes(&a[1]).unwrap();
    let spec = Spec::new(boxes, a[2].parse::<f64>().unwrap().to_radians(), a[3].parse().unwrap()).unwrap();
    let r = enumerate(&spec, Options::default()).unwrap();
    println!("{}", serde_json::to_string_pretty(&r).unwrap());
}
