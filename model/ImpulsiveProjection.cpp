#include "model/ImpulsiveProjection.h"
#include "model/SimTKUsing.h"

#include <Eigen/Dense>


namespace amt {

double applyInelasticImpulse(const MultibodySystem& system, State& s, double tol) {
    const SimbodyMatterSubsystem& matter = system.getMatterSubsystem();
    system.realize(s, Stage::Velocity);
    const double ke0 = system.calcKineticEnergy(s);
    const Vector& verr = s.getUErr();
    const int m = verr.size(), n = s.getNU();
    if (m == 0 || verr.normInf() == 0) return 0;

    Matrix Gall, Msim;
    matter.calcG(s, Gall);  // rows [P; V; A]: the first mp+mv belong to the velocity errors
    matter.calcM(s, Msim);
    Eigen::MatrixXd G(m, n), M(n, n);
    Eigen::VectorXd e(m);
    for (int i = 0; i < m; ++i) {
        e[i] = verr[i];
        for (int j = 0; j < n; ++j) G(i, j) = Gall(i, j);
    }
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) M(i, j) = Msim(i, j);
    const Eigen::MatrixXd MinvGt = M.ldlt().solve(G.transpose());
    // Complete orthogonal decomposition tolerates redundant constraint rows.
    const Eigen::VectorXd lambda = (G * MinvGt).completeOrthogonalDecomposition().solve(e);
    const Eigen::VectorXd du = MinvGt * lambda;
    for (int j = 0; j < n; ++j) s.updU()[j] -= du[j];
    system.realize(s, Stage::Velocity);
    system.projectU(s, tol);
    system.realize(s, Stage::Velocity);
    return ke0 - system.calcKineticEnergy(s);
}

} // namespace amt
