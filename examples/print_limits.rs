fn main() {
    for m in steplab::Method::builtin() {
        let l = steplab::limits(&m, &Default::default());
        println!("{:32} {:?} {:?} {:?}", l.method, l.omega_stable, l.delta_stable, l.delta_monotone);
    }
}
