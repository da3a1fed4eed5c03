#include "core/ImpulsiveProjection.h"

#include "core/SimTKUsing.h"

#include <Eigen/Dense>

namespace amt {

double applyImpulse(const MultibodySystem& system, State& s, double tol, const std::vector<VelocityTarget>& extra) {
    const SimbodyMatterSubsystem& matter = system.getMatterSubsystem();
    system.realize(s, Stage::Velocity);
    const double ke0 = system.calcKineticEnergy(s);
    const Vector& verr = s.getUErr();
    const int mc = verr.size(), n = s.getNU(), m = mc + int(extra.size());
    if (m == 0) return 0;

    Matrix Gall, Msim;
    matter.calcG(s, Gall);  // rows [P; V; A]: the first mp+mv belong to the velocity errors
    matter.calcM(s, Msim);
    Eigen::MatrixXd A(m, n), M(n, n);
    Eigen::VectorXd r(m);  // current minus wanted value of each row
    const Vector& u = s.getU();
    for (int i = 0; i < mc; ++i) {
        r[i] = verr[i];
        for (int j = 0; j < n; ++j) A(i, j) = Gall(i, j);
    }
    for (std::size_t k = 0; k < extra.size(); ++k) {
        const int i = mc + int(k);
        double cu = 0;
        for (int j = 0; j < n; ++j) {
            A(i, j) = extra[k].coef[j];
            cu += extra[k].coef[j] * u[j];
        }
        r[i] = cu - extra[k].target;
    }
    if (r.lpNorm<Eigen::Infinity>() == 0) return 0;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) M(i, j) = Msim(i, j);
    const Eigen::MatrixXd MinvAt = M.ldlt().solve(A.transpose());
    // Complete orthogonal decomposition tolerates redundant rows (e.g. a
    // contact that duplicates an enabled constraint).
    const Eigen::VectorXd lambda = (A * MinvAt).completeOrthogonalDecomposition().solve(r);
    const Eigen::VectorXd du = MinvAt * lambda;
    for (int j = 0; j < n; ++j) s.updU()[j] -= du[j];
    system.realize(s, Stage::Velocity);
    if (extra.empty() && mc > 0) {
        system.projectU(s, tol);
        system.realize(s, Stage::Velocity);
    }
    return ke0 - system.calcKineticEnergy(s);
}

}  // namespace amt
