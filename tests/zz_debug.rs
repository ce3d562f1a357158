#![allow(clippy::unwrap_used)]
use vbisweep::bridge::{BridgeModel, BridgeSpec, Supports};
use vbisweep::math::dense;
#[test]
fn dbg() {
    let model = BridgeModel::build(&BridgeSpec::paper_sec43(7, Supports::Hinged)).unwrap();
    let n = model.n_free;
    let (vals, _) = dense::generalized_eigen(n, &model.K.to_dense(), &model.M.to_dense()).unwrap();
    println!("lam min {:e} max {:e}", vals[0], vals[n-1]);
    let (mv, _) = dense::symmetric_eigen(n, &model.M.to_dense()).unwrap();
    println!("M eig min {:e} max {:e}", mv[0], mv[n-1]);
    // nalgebra reference
    let kd = nalgebra::DMatrix::from_row_slice(n, n, &model.K.to_dense());
    let md = nalgebra::DMatrix::from_row_slice(n, n, &model.M.to_dense());
    let l = md.clone().cholesky().unwrap();
    let li = l.l().try_inverse().unwrap();
    let a = &li * kd * li.transpose();
    let a = (&a + a.transpose()) * 0.5;
    let mut ev: Vec<f64> = a.symmetric_eigen().eigenvalues.iter().cloned().collect();
    ev.sort_by(|x, y| x.total_cmp(y));
    for k in 0..8 { println!("nalgebra {k}: {:.8} faer {:.8}", ev[k].sqrt()/(2.0*std::f64::consts::PI), vals[k].sqrt()/(2.0*std::f64::consts::PI)); }
    // faer directly on same A
    let ad: Vec<f64> = (0..n*n).map(|i| a[(i / n, i % n)]).collect();
    let (fv, _) = dense::symmetric_eigen(n, &ad).unwrap();
    for k in 0..8 { println!("faer-on-nalgebra-A {k}: {:.8}", fv[k].sqrt()/(2.0*std::f64::consts::PI)); }
    println!("A max {:e}", ad.iter().fold(0.0f64, |m, v| m.max(v.abs())));
}
