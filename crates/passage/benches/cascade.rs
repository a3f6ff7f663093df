//! The 1000-vehicle cascade of the two-mass quarter car with flights on a ring of 8 wavelengths
//! × 256 samples (2048 knot intervals), single threaded, the way a campaign drives it: each
//! vehicle's periodic lap through the passage (the exact two-mass driver, point contact, its
//! warm start from the previous vehicle with the drift extrapolated), its cell loads deforming
//! the road by the linear law `Δu = p F_t`, the road's spline refitted in place.

use criterion::{Criterion, criterion_group, criterion_main};
use std::f64::consts::TAU;
use std::hint::black_box;
use washboard_integrator::Options;
use washboard_passage::{
    Driver, DriverChoice, Lap, LoadWindow, Passage, PassageConfig, PassageWork, Vehicle,
};
use washboard_road::PeriodicCubicSpline;
use washboard_vehicle::hybrid::SteadySettings;
use washboard_vehicle::{ContactLaw, QuarterCar, Suspension, Tyre, Wheel, WheeledQuarterCar};

const WAVELENGTHS: usize = 8;
const PER_WAVELENGTH: usize = 256;

fn bench(c: &mut Criterion) {
    let spacing = TAU / PER_WAVELENGTH as f64;
    let config = PassageConfig {
        speed: 1.5,
        spacing,
        samples: WAVELENGTHS * PER_WAVELENGTH,
        window: LoadWindow::Cell,
        gravity: 9.81,
        contact: ContactLaw::Unilateral,
        options: Options::default(),
        steady: SteadySettings {
            tol: 1e-10,
            max_periods: 200,
            give_up_early: false,
        },
    };
    let car = WheeledQuarterCar {
        body: QuarterCar {
            mass: 1.0,
            suspension: Suspension {
                bilinear: 0.5,
                ..Suspension::linear(1.0, 0.2)
            },
        },
        wheel: Wheel {
            mass: 0.1,
            tyre: Tyre {
                stiffness: 10.0,
                damping: 0.0,
            },
        },
    };
    let passage =
        Passage::new(&Vehicle::WheeledQuarterCar(car), config, DriverChoice::Auto).unwrap();
    assert!(matches!(passage.driver(), Driver::ExactWheeled(_)));
    let p = 1e-3;
    // The wheel hops on the ripple once it has grown (about 25 flights per lap from vehicle
    // 400 on); a stronger growth or a lighter gravity turns the hopping irregular.
    let cascade = |vehicles: usize| {
        let mut u: Vec<f64> = (0..config.samples)
            .map(|i| 0.1 * (i as f64 * spacing).cos())
            .collect();
        let mut spline = PeriodicCubicSpline::new(&u, spacing).unwrap();
        let (mut work, mut lap, mut warm) = (PassageWork::new(), Lap::empty(), None);
        let (mut flights, mut laps) = (0, 0);
        for _ in 0..vehicles {
            spline.refit(&u).unwrap();
            passage
                .steady_lap_into(&spline, warm.as_ref(), &mut work, &mut lap)
                .unwrap();
            flights += lap.contact[0].flights;
            laps += lap.stats.laps;
            for (ui, f) in u.iter_mut().zip(&lap.loads) {
                *ui += p * f;
            }
            warm = Some(lap.warm.clone());
        }
        (flights, laps)
    };
    let (flights, laps) = cascade(1000);
    assert!(flights >= 1000, "the cascade must fly: {flights} flights");
    eprintln!("cascade: {flights} flights, {laps} laps over 1000 vehicles");
    let mut group = c.benchmark_group("cascade");
    group.sample_size(10);
    group.bench_function("2dof_exact_1000_vehicles_flights_8x256", |b| {
        b.iter(|| cascade(black_box(1000)))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
