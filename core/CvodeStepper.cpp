#include "core/CvodeStepper.h"
#include "core/SimTKUsing.h"
#include "core/WitnessEvent.h"

#include "core/CvodeStepper_internal.h"

#include <cvode/cvode.h>
#include <cvode/cvode_proj.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace amt {

using SimTK::Array_;
using SimTK::Event;
using SimTK::EventId;
using SimTK::EventTriggerInfo;
using SimTK::HandleEventsOptions;
using SimTK::HandleEventsResults;
using SimTK::ProjectOptions;
using SimTK::ProjectResults;
using SimTK::System;

namespace {
constexpr double kNoStop = 1e300;    // CVODE 6.4 cannot clear a stop time: one beyond any run
constexpr int kPatternRefresh = 25;  // structured Jacobians between relearnt patterns
/** Newton's convergence test, of the error tolerance (CVODE's default 0.1;
CPodes' 0.01): a corrector solved closer leaves the local error estimate
cleaner, fewer error-test failures and longer steps — on the default run
3,635 steps and 15,336 realisations against 4,855 and 17,034 at 0.1 (0.05:
4,330 and 16,237; 0.005: 3,571 and 15,785). */
constexpr double kNewtonConvergence = 0.01;
constexpr double kPatternMiss = 0.1;  // patternHolds' bound on a missing entry's weighted share
}  // namespace

class CvodeStepper::Impl {
public:
    Impl(const System& system, const CvodeOptions& options) : sys_(system), opt_(options) {
        if (SUNContext_Create(nullptr, &ctx_) != 0) throw std::runtime_error("CVODE: no SUNDIALS context");
        if (opt_.jacobian != "structured" && opt_.jacobian != "dense")
            throw std::invalid_argument("unknown Jacobian '" + opt_.jacobian + "' (expected structured or dense)");
    }
    ~Impl() {
        release();
        SUNContext_Free(&ctx_);
    }

    void initialize(const State& initial);
    void stepTo(double tOut);
    const State& state() const { return out_; }
    const State& advanced();
    const State& lastTrial();
    double time() const { return out_.getTime(); }
    CvodeStats stats() const;

    // CVODE callbacks (C linkage wrappers below).
    int rhs(double t, const double* y, double* ydot);
    int roots(double t, const double* y, double* g);
    int jacobian(double t, N_Vector y, N_Vector fy, SUNMatrix J, N_Vector scratch);
    int project(double t, const double* y, double* corr);
    void keep(SUNMatrix J) {
        if (!lastJ_) lastJ_ = SUNMatClone(J);
        SUNMatCopy(J, lastJ_);
        haveLastJ_ = true;
    }
    void error(const char* msg) { lastError_ = msg; }

private:
    void release();
    void setup(const State& s);
    /** (Re)starts CVODE at `s`; `sameMode`: nothing at Instance stage or
    below changed since the last Jacobian, which then serves the first step. */
    void restart(const State& s, bool sameMode = false);
    void bankCounters();
    void loadY(State& s, double t, const double* y) const;
    bool holds(const State& s, double t, const double* y) const;
    void realizeDerivatives(State& s) const;
    void handle(Event::Cause cause, const Array_<EventId>& ids, double t, bool atStopTime);
    void setStopTime(double tStop);
    void sampleAt(double t);
    [[noreturn]] void fail(int flag, double t) const;
    void learnPattern(double t, const double* y, const double* fy, SUNMatrix J);
    std::vector<double> increments(const double* y, const double* fy, double* minIncrement = nullptr) const;
    bool patternHolds(double t, const double* y, const double* fy, double minInc, SUNMatrix J);
    /** Realises `s` to Velocity, prescribing and projecting q then u; false if
    a projection did not succeed (with DontThrow in `po`). */
    bool projectOnto(State& s, const ProjectOptions& po) const;

    const System& sys_;
    CvodeOptions opt_;
    SUNContext ctx_ = nullptr;
    void* cv_ = nullptr;
    N_Vector y_ = nullptr, atol_ = nullptr, ewt_ = nullptr;
    SUNMatrix A_ = nullptr;
    SUNLinearSolver ls_ = nullptr;
    int ny_ = 0, nq_ = 0, nu_ = 0;

    State work_;  // the right-hand side's state: the current discrete variables, any (t, y)
    State out_;   // the state reported at the last stepTo time (or event)
    State adv_;   // the last accepted internal state, made on demand
    Array_<EventTriggerInfo> triggers_;
    std::vector<int> rootDir_, rootsFound_;
    double lastEventTime_ = -std::numeric_limits<double>::infinity();
    double stopTime_ = kNoStop;
    std::string lastError_;
    double trialT_ = 0;
    std::vector<double> trialY_;  // the argument of the last right-hand side
    State trial_;

    /** The learnt pattern of one mode (its enabled constraints + appendModeKey) and the structured Jacobians
    formed on it since it was last relearnt. A mode's own pattern: a body
    released by a contact depends on states its constrained motion did not. */
    struct ModePattern {
        internal::JacobianStructure structure;
        long sinceLearnt = 0;
    };
    std::map<std::vector<int>, ModePattern> modePatterns_;
    ModePattern* pattern_ = nullptr;  // the current mode's
    /** The union of every mode's learnt pattern: a new mode's first guess,
    checked like any pattern (patternHolds) instead of learnt afresh. */
    internal::JacobianStructure allModes_;
    std::vector<int> structuredQRate_;
    void selectPattern(const State& s);
    long groupSum_ = 0, structuredJacs_ = 0;
    SUNMatrix lastJ_ = nullptr;  // the last Jacobian formed, for the first step after a restart
    bool haveLastJ_ = false, reuseAtRestart_ = false;
    bool rootPending_ = false;  // a root return handled without a restart, CVODE not yet past it
    long zeroRestarts_ = 0, patternMisses_ = 0;
    long jacReuses_ = 0;

    CvodeStats banked_;  // counters of CVODE instances before the last re-initialisation
    long realizations_ = 0, jacRealizations_ = 0, rootRealizations_ = 0, jacobians_ = 0, projections_ = 0;
    long restarts_ = 0, rootReturns_ = 0, scheduled_ = 0, patterns_ = 0;
};

namespace {
CvodeStepper::Impl& impl(void* p) { return *static_cast<CvodeStepper::Impl*>(p); }
int cvRhs(realtype t, N_Vector y, N_Vector yd, void* p) {
    return impl(p).rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(yd));
}
int cvRoots(realtype t, N_Vector y, realtype* g, void* p) { return impl(p).roots(t, N_VGetArrayPointer(y), g); }
int cvJac(realtype t, N_Vector y, N_Vector fy, SUNMatrix J, void* p, N_Vector tmp, N_Vector, N_Vector) {
    return impl(p).jacobian(t, y, fy, J, tmp);
}
int cvProj(realtype t, N_Vector y, N_Vector corr, realtype, N_Vector, void* p) {
    return impl(p).project(t, N_VGetArrayPointer(y), N_VGetArrayPointer(corr));
}
void cvError(int, const char*, const char*, char* msg, void* p) { impl(p).error(msg); }
}  // namespace

void CvodeStepper::Impl::release() {
    if (cv_) CVodeFree(&cv_);
    if (ls_) SUNLinSolFree(ls_);
    if (A_) SUNMatDestroy(A_);
    if (lastJ_) SUNMatDestroy(lastJ_);
    lastJ_ = nullptr;
    haveLastJ_ = reuseAtRestart_ = false;
    for (N_Vector* v : {&y_, &atol_, &ewt_})
        if (*v) N_VDestroy(*v), *v = nullptr;
    ls_ = nullptr;
    A_ = nullptr;
}

void CvodeStepper::Impl::loadY(State& s, double t, const double* y) const {
    s.updTime() = t;
    Vector& Y = s.updY();
    for (int i = 0; i < ny_; ++i) Y[i] = y[i];
}

/** Whether `s` is at (t, y) to rounding: CVODE adds a projection's
correction to its own vector, so the projected state it then evaluates the
root functions on differs from the one projected by an ulp. */
bool CvodeStepper::Impl::holds(const State& s, double t, const double* y) const {
    if (s.getTime() != t) return false;
    const Vector& Y = s.getY();
    const double eps = 4 * std::numeric_limits<double>::epsilon();
    for (int i = 0; i < ny_; ++i)
        if (std::abs(Y[i] - y[i]) > eps * std::max(std::abs(Y[i]), std::abs(y[i]))) return false;
    return true;
}

void CvodeStepper::Impl::realizeDerivatives(State& s) const {
    sys_.realize(s, Stage::Time);
    sys_.prescribeQ(s);
    sys_.realize(s, Stage::Position);
    sys_.prescribeU(s);
    sys_.realize(s, Stage::Acceleration);
}

bool CvodeStepper::Impl::projectOnto(State& s, const ProjectOptions& po) const {
    sys_.realize(s, Stage::Time);
    sys_.prescribeQ(s);
    sys_.realize(s, Stage::Position);
    ProjectResults pr;
    Vector noErr;
    sys_.projectQ(s, noErr, po, pr);
    if (pr.getExitStatus() != ProjectResults::Succeeded) return false;
    sys_.prescribeU(s);
    sys_.realize(s, Stage::Velocity);
    sys_.projectU(s, noErr, po, pr);
    return pr.getExitStatus() == ProjectResults::Succeeded;
}

int CvodeStepper::Impl::rhs(double t, const double* y, double* ydot) {
    trialT_ = t;
    trialY_.assign(y, y + ny_);
    try {
        loadY(work_, t, y);
        realizeDerivatives(work_);
        ++realizations_;
        const Vector& yd = work_.getYDot();
        for (int i = 0; i < ny_; ++i) ydot[i] = yd[i];
        return 0;
    } catch (const std::exception& e) {
        lastError_ = e.what();
        return 1;  // recoverable: CVODE retries with a smaller step
    }
}

int CvodeStepper::Impl::roots(double t, const double* y, double* g) {
    try {
        // At the end of a step CVODE asks for the roots at the state it has
        // just projected: keep its Position and Velocity realisation.
        if (!holds(work_, t, y)) loadY(work_, t, y);
        realizeDerivatives(work_);
        ++realizations_;
        ++rootRealizations_;
        const Vector& w = work_.getEventTriggers();
        for (int i = 0; i < w.size(); ++i) g[i] = triggerValueAsZero(w[i]);
        return 0;
    } catch (const std::exception& e) {
        lastError_ = e.what();
        return 1;
    }
}

int CvodeStepper::Impl::project(double t, const double* y, double* corr) {
    try {
        loadY(work_, t, y);
        ProjectOptions po(opt_.constraintTolerance);
        po.setOption(ProjectOptions::LocalOnly);
        po.setOption(ProjectOptions::DontThrow);
        if (!projectOnto(work_, po)) return 1;
        ++projections_;
        const Vector& Y = work_.getY();
        for (int i = 0; i < ny_; ++i) corr[i] = Y[i] - y[i];
        return 0;
    } catch (const std::exception& e) {
        lastError_ = e.what();
        return 1;
    }
}

/* Jacobian of ẏ = f(t, y). Increments as CVODE's own difference quotient
(cvLsDenseDQJac): σ_j = max(√ε·|y_j|, minInc/w_j). */
std::vector<double> CvodeStepper::Impl::increments(const double* y, const double* fy, double* minIncrement) const {
    CVodeGetErrWeights(cv_, ewt_);
    const double* w = N_VGetArrayPointer(ewt_);
    double h = 0;
    CVodeGetCurrentStep(cv_, &h);
    double fnorm = 0;
    for (int i = 0; i < ny_; ++i) fnorm += (fy[i] * w[i]) * (fy[i] * w[i]);
    fnorm = std::sqrt(fnorm / ny_);
    const double eps = std::numeric_limits<double>::epsilon();
    const double minInc = fnorm != 0 ? 1000 * std::abs(h) * eps * ny_ * fnorm : 1.0;
    std::vector<double> inc(ny_);
    for (int j = 0; j < ny_; ++j) inc[j] = std::max(std::sqrt(eps) * std::abs(y[j]), minInc / w[j]);
    if (minIncrement) *minIncrement = minInc;
    return inc;
}

/** Checks a structured Jacobian J with one more right-hand side, along
v_j = ±minInc/w_j (the same size in CVODE's weights in every state): the
residual r = f(y + v) − f(y) − J·v shows a dependence the learnt pattern lacks
(one exactly 0 where it was learnt: a closed orifice, a body at rest, a
saturated law), which can let Newton converge to a wrong step. h·w_i·|r_i|
against max w_j·|v_j| is that entry's share of the Newton matrix I − γJ. */
bool CvodeStepper::Impl::patternHolds(double t, const double* y, const double* fy, double minInc, SUNMatrix J) {
    const double* w = N_VGetArrayPointer(ewt_);
    double h = 0;
    CVodeGetCurrentStep(cv_, &h);
    std::vector<double> yp(y, y + ny_), fp(ny_), r(ny_);
    double vmax = 0;
    for (int j = 0; j < ny_; ++j) {
        yp[j] = y[j] + ((j * 7919) % 3 == 1 ? -1 : 1) * minInc / w[j];  // signs fixed, not all alike
        vmax = std::max(vmax, std::abs(yp[j] - y[j]) * w[j]);
    }
    if (rhs(t, yp.data(), fp.data()) != 0) return false;
    ++jacRealizations_;
    for (int i = 0; i < ny_; ++i) r[i] = fp[i] - fy[i];
    for (int j = 0; j < ny_; ++j) {
        const double vj = yp[j] - y[j];
        const double* col = SUNDenseMatrix_Column(J, j);
        for (int i = 0; i < ny_; ++i) r[i] -= col[i] * vj;
    }
    double worst = 0;
    for (int i = 0; i < ny_; ++i) worst = std::max(worst, std::abs(h) * w[i] * std::abs(r[i]));
    worst = vmax > 0 ? worst / vmax : 0;
    return worst <= kPatternMiss;
}

void CvodeStepper::Impl::learnPattern(double t, const double* y, const double* fy, SUNMatrix J) {
    const std::vector<double> inc = increments(y, fy);
    std::vector<double> yp(y, y + ny_), fp(ny_);
    for (int j = 0; j < ny_; ++j) {
        yp[j] = y[j] + inc[j];
        if (rhs(t, yp.data(), fp.data()) != 0) throw std::runtime_error(lastError_);
        ++jacRealizations_;
        double* col = SUNDenseMatrix_Column(J, j);
        for (int i = 0; i < ny_; ++i) col[i] = (fp[i] - fy[i]) / inc[j];
        yp[j] = y[j];
    }
    std::vector<const double*> columns(ny_);
    for (int j = 0; j < ny_; ++j) columns[j] = SUNDenseMatrix_Column(J, j);
    pattern_->structure.learn(columns);
    allModes_.learn(columns);
    ++patterns_;
}

int CvodeStepper::Impl::jacobian(double t, N_Vector yv, N_Vector fyv, SUNMatrix J, N_Vector) {
    const double* y = N_VGetArrayPointer(yv);
    const double* fy = N_VGetArrayPointer(fyv);
    try {
        if (reuseAtRestart_ && haveLastJ_) {  // the first Newton matrix after a restart in the same mode
            reuseAtRestart_ = false;
            SUNMatCopy(lastJ_, J);
            ++jacReuses_;
            return 0;
        }
        reuseAtRestart_ = false;
        ++jacobians_;
        const internal::JacobianStructure& structure = pattern_->structure;
        const bool relearn = opt_.jacobian == "dense" || !structure.valid() || pattern_->sinceLearnt >= kPatternRefresh;
        if (relearn) {
            learnPattern(t, y, fy, J);
            pattern_->sinceLearnt = 0;
            keep(J);
            return 0;
        }
        ++pattern_->sinceLearnt;
        double minInc = 0;
        const std::vector<double> inc = increments(y, fy, &minInc);
        SUNMatZero(J);
        std::vector<double> yp(y, y + ny_), fp(ny_);
        for (const std::vector<int>& group : structure.groups()) {
            for (int j : group) yp[j] = y[j] + inc[j];
            if (rhs(t, yp.data(), fp.data()) != 0) return 1;
            ++jacRealizations_;
            for (int j : group) {
                double* col = SUNDenseMatrix_Column(J, j);
                for (int i : structure.rows(j)) col[i] = (fp[i] - fy[i]) / inc[j];
                yp[j] = y[j];
            }
        }
        for (const auto& [qRow, uCol] : structure.exactRows()) SUNDenseMatrix_Column(J, uCol)[qRow] = 1.0;
        groupSum_ += long(structure.groups().size());
        ++structuredJacs_;
        if (!patternHolds(t, y, fy, minInc, J)) {  // learn the missing dependence now
            ++patternMisses_;
            learnPattern(t, y, fy, J);
            pattern_->sinceLearnt = 0;
        }
        keep(J);
        return 0;
    } catch (const std::exception& e) {
        lastError_ = e.what();
        return 1;
    }
}

void CvodeStepper::Impl::setup(const State& s) {
    release();
    ny_ = s.getNY();
    nq_ = s.getNQ();
    nu_ = s.getNU();
    y_ = N_VNew_Serial(ny_, ctx_);
    atol_ = N_VNew_Serial(ny_, ctx_);
    ewt_ = N_VNew_Serial(ny_, ctx_);
    for (int i = 0; i < ny_; ++i) N_VGetArrayPointer(y_)[i] = s.getY()[i];
    // Absolute tolerance = accuracy × the state's unit (1/weight): a q takes
    // the unit of the u that is its rate, as Simbody's own error norm does.
    const Vector& wu = s.getUWeights();
    const Vector& wz = s.getZWeights();
    double* a = N_VGetArrayPointer(atol_);
    const std::vector<int> qRate = internal::exactRateOfQ(sys_, s);
    for (int i = 0; i < nq_; ++i) a[i] = opt_.accuracy / (qRate[i] >= 0 ? wu[qRate[i]] : 1.0);
    for (int i = 0; i < nu_; ++i) a[nq_ + i] = opt_.accuracy / wu[i];
    for (int i = 0; i < s.getNZ(); ++i) a[nq_ + nu_ + i] = opt_.accuracy / wz[i];
    structuredQRate_ = opt_.jacobian == "structured" ? qRate : std::vector<int>(nq_, -1);
    modePatterns_.clear();
    pattern_ = nullptr;
    allModes_.reset(ny_, nq_, structuredQRate_);

    cv_ = CVodeCreate(CV_BDF, ctx_);
    if (!cv_) throw std::runtime_error("CVODE: CVodeCreate failed");
    CVodeSetErrHandlerFn(cv_, cvError, this);
    CVodeSetUserData(cv_, this);
    if (CVodeInit(cv_, cvRhs, s.getTime(), y_) != CV_SUCCESS) fail(CV_ILL_INPUT, s.getTime());
    CVodeSVtolerances(cv_, opt_.accuracy, atol_);
    A_ = SUNDenseMatrix(ny_, ny_, ctx_);
    ls_ = SUNLinSol_Dense(y_, A_, ctx_);
    CVodeSetLinearSolver(cv_, ls_, A_);
    CVodeSetJacFn(cv_, cvJac);
    CVodeSetMaxStep(cv_, opt_.maxStep);
    CVodeSetMinStep(cv_, opt_.minStep);
    CVodeSetMaxNumSteps(cv_, 1000000000L);
    CVodeSetMaxHnilWarns(cv_, -1);
    CVodeSetNonlinConvCoef(cv_, kNewtonConvergence);
    if (s.getNYErr() > 0) {
        CVodeSetProjFn(cv_, cvProj);
        CVodeSetProjErrEst(cv_, SUNFALSE);
    }
    const int nt = s.getNEventTriggers();
    rootsFound_.assign(nt, 0);
    if (nt > 0) {
        CVodeRootInit(cv_, nt, cvRoots);
        CVodeSetNoInactiveRootWarn(cv_);
    }
    stopTime_ = kNoStop;
    CVodeSetStopTime(cv_, stopTime_);
}

/** Trigger directions from Simbody's trigger info (they may change with the mode). */
void CvodeStepper::Impl::restart(const State& s, bool sameMode) {
    if (!cv_) {
        setup(s);
    } else {
        bankCounters();
        for (int i = 0; i < ny_; ++i) N_VGetArrayPointer(y_)[i] = s.getY()[i];
        if (CVodeReInit(cv_, s.getTime(), y_) != CV_SUCCESS) fail(CV_ILL_INPUT, s.getTime());
        reuseAtRestart_ = sameMode;
        stopTime_ = kNoStop;
        CVodeSetStopTime(cv_, stopTime_);
        ++restarts_;
    }
    work_ = s;
    rootPending_ = false;
    if (!sameMode || !pattern_) selectPattern(s);
    sys_.calcEventTriggerInfo(s, triggers_);
    rootDir_.assign(triggers_.size(), 0);
    for (std::size_t i = 0; i < triggers_.size(); ++i) {
        const bool falling = triggers_[i].shouldTriggerOnFallingSignTransition();
        const bool rising = triggers_[i].shouldTriggerOnRisingSignTransition();
        rootDir_[i] = falling && rising ? 0 : (falling ? -1 : 1);
    }
    if (!rootDir_.empty()) CVodeSetRootDirection(cv_, rootDir_.data());
}

void CvodeStepper::Impl::selectPattern(const State& s) {
    std::vector<int> key = internal::enabledConstraints(sys_, s);
    if (opt_.appendModeKey) opt_.appendModeKey(s, key);
    auto [it, created] = modePatterns_.try_emplace(std::move(key));
    if (created) it->second.structure = allModes_;
    pattern_ = &it->second;
}

namespace {
/** Adds a CVODE instance's own counters (zeroed by CVodeReInit) to `r`. */
void addCounters(void* cv, CvodeStats& r) {
    long v = 0;
    CVodeGetNumSteps(cv, &v), r.steps += v;
    CVodeGetNumErrTestFails(cv, &v), r.errorTestFailures += v;
    CVodeGetNumNonlinSolvConvFails(cv, &v), r.convergenceFailures += v;
    CVodeGetNumNonlinSolvIters(cv, &v), r.newtonIterations += v;
    CVodeGetNumLinSolvSetups(cv, &v), r.linearSolverSetups += v;
}
}  // namespace

void CvodeStepper::Impl::bankCounters() { addCounters(cv_, banked_); }

CvodeStats CvodeStepper::Impl::stats() const {
    CvodeStats r = banked_;
    if (cv_) addCounters(cv_, r);
    r.realizations = realizations_;
    r.jacobianRealizations = jacRealizations_;
    r.rootRealizations = rootRealizations_;
    r.jacobianEvaluations = jacobians_;
    r.projections = projections_;
    r.restarts = restarts_;
    r.zeroWitnessRestarts = zeroRestarts_;
    r.patternMisses = patternMisses_;
    r.rootReturns = rootReturns_;
    r.scheduledEvents = scheduled_;
    r.patternsLearnt = patterns_;
    r.jacobianReuses = jacReuses_;
    r.meanColumnGroups = structuredJacs_ ? double(groupSum_) / structuredJacs_ : 0.0;
    return r;
}

void CvodeStepper::Impl::initialize(const State& initial) {
    State s = initial;
    sys_.realizeModel(s);
    sys_.realize(s, Stage::Instance);
    SimTK_ERRCHK_ALWAYS(!sys_.hasTimeAdvancedEvents(), "CvodeStepper::initialize()",
                        "time-advanced events are not supported by the cvode integrator");
    projectOnto(s, ProjectOptions(opt_.constraintTolerance));  // throws on failure
    HandleEventsOptions ho(opt_.constraintTolerance);
    HandleEventsResults hr;
    sys_.handleEvents(s, Event::Cause::Initialization, Array_<EventId>(), ho, hr);
    SimTK_ERRCHK_ALWAYS(hr.getExitStatus() != HandleEventsResults::ShouldTerminate, "CvodeStepper::initialize()",
                        "an initialization event handler requested termination");
    realizeDerivatives(s);
    lastEventTime_ = -std::numeric_limits<double>::infinity();
    if (cv_) release();
    cv_ = nullptr;
    restart(s);
    out_ = s;  // a State copy keeps its cache through Instance stage only
    realizeDerivatives(out_);
}

void CvodeStepper::Impl::setStopTime(double tStop) {
    if (tStop == stopTime_) return;
    stopTime_ = tStop;
    CVodeSetStopTime(cv_, tStop);
}

/** Handles the events `ids` on the state at `t` held in y_ (CVODE's output),
then restarts CVODE if a handler changed the state below Report stage (and at
a scheduled stop, if restartAtBreakpoints). */
void CvodeStepper::Impl::handle(Event::Cause cause, const Array_<EventId>& ids, double t, bool atStopTime) {
    State s = work_;
    loadY(s, t, N_VGetArrayPointer(y_));
    realizeDerivatives(s);
    HandleEventsOptions ho(opt_.constraintTolerance);
    HandleEventsResults hr;
    sys_.handleEvents(s, cause, ids, ho, hr);
    if (hr.getExitStatus() == HandleEventsResults::ShouldTerminate)
        throw std::runtime_error("an event handler requested termination");
    if (hr.getExitStatus() == HandleEventsResults::Failed)
        throw std::runtime_error("an event handler failed: " + hr.getMessage());
    realizeDerivatives(s);
    const Stage lowest = hr.getLowestModifiedStage();

    const bool restarting = lowest < Stage::Report || (atStopTime && opt_.restartAtBreakpoints);
    if (restarting) restart(s, lowest > Stage::Instance);
    // Not restarted after a root return: CVODE refuses to go on if a root
    // function it watches is exactly 0 here and just after (a body resting
    // where its witness is 0); stepTo then restarts, which masks it.
    rootPending_ = !restarting && cause == Event::Cause::Triggered;
    out_ = s;
    realizeDerivatives(out_);
}

/** out_ := CVODE's interpolant at t (in y_), projected onto the constraints. */
void CvodeStepper::Impl::sampleAt(double t) {
    out_ = work_;
    loadY(out_, t, N_VGetArrayPointer(y_));
    ProjectOptions po(opt_.constraintTolerance);
    po.setOption(ProjectOptions::LocalOnly);
    projectOnto(out_, po);  // throws on failure
    sys_.realize(out_, Stage::Acceleration);
}

void CvodeStepper::Impl::fail(int flag, double t) const {
    std::ostringstream os;
    os.precision(9);
    os << "CVODE " << CVodeGetReturnFlagName(flag) << " at t = " << t << " s";
    if (!lastError_.empty()) os << ": " << lastError_;
    throw std::runtime_error(os.str());
}

void CvodeStepper::Impl::stepTo(double tOut) {
    const double eps = 16 * std::numeric_limits<double>::epsilon();
    for (;;) {
        const double tCur = out_.getTime();
        double tSched = Infinity;
        Array_<EventId> schedIds;
        sys_.realize(out_, Stage::Time);
        sys_.calcTimeOfNextScheduledEvent(out_, tSched, schedIds, lastEventTime_ != tCur);
        if (tSched <= tCur + eps * std::max(1.0, std::abs(tCur))) {
            // Due now (at the start, or reported before it was handled), or a
            // rounding error ahead: handled at its own time, so that the next
            // query, which excludes that time, moves on.
            for (int i = 0; i < ny_; ++i) N_VGetArrayPointer(y_)[i] = out_.getY()[i];
            work_ = out_;
            ++scheduled_;
            const double at = std::max(tCur, tSched);
            lastEventTime_ = at;
            handle(Event::Cause::Scheduled, schedIds, at, true);
            continue;
        }
        if (tCur >= tOut) return;
        if (tOut - tCur <= 64 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(tOut))) {
            // Closer than CVODE can step (an output time a rounding error past
            // an event's): the state is the same, only its time moves.
            out_.updTime() = tOut;
            realizeDerivatives(out_);
            return;
        }
        const double target = std::min(tOut, tSched);
        double tn = 0;
        CVodeGetCurrentTime(cv_, &tn);
        setStopTime(tSched < Infinity && tSched > tn ? tSched : kNoStop);
        double tret = tCur;
        lastError_.clear();
        const int flag = CVode(cv_, target, y_, &tret, CV_NORMAL);
        if (flag == CV_ILL_INPUT && rootPending_) {
            // "Root found at and very near t" (see handle): restart at the
            // handled state, which masks the witness that sits at 0.
            ++zeroRestarts_;
            restart(out_, true);
            continue;
        }
        rootPending_ = false;
        if (flag < 0) fail(flag, tret);
        if (flag == CV_ROOT_RETURN) {
            ++rootReturns_;
            CVodeGetRootInfo(cv_, rootsFound_.data());
            Array_<EventId> ids;
            for (std::size_t i = 0; i < rootsFound_.size(); ++i)
                if (rootsFound_[i] != 0) ids.push_back(triggers_[i].getEventId());
            handle(Event::Cause::Triggered, ids, tret, false);
            continue;
        }
        if (tret >= tOut) {  // report before any event due at the same time (as TimeStepper)
            sampleAt(tOut);
            return;
        }
        // Reached the scheduled event at tSched (CVODE's stop time).
        ++scheduled_;
        lastEventTime_ = tret;
        handle(Event::Cause::Scheduled, schedIds, tret, true);
    }
}

const State& CvodeStepper::Impl::lastTrial() {
    trial_ = work_;
    if (int(trialY_.size()) == ny_) loadY(trial_, trialT_, trialY_.data());
    return trial_;
}

const State& CvodeStepper::Impl::advanced() {
    double tn = out_.getTime();
    if (cv_) CVodeGetCurrentTime(cv_, &tn);
    adv_ = work_;
    N_Vector yn = N_VClone(y_);
    if (cv_ && CVodeGetDky(cv_, tn, 0, yn) == CV_SUCCESS) {
        loadY(adv_, tn, N_VGetArrayPointer(yn));
    } else {
        adv_ = out_;
    }
    N_VDestroy(yn);
    try {
        realizeDerivatives(adv_);
    } catch (const std::exception&) {
        adv_ = out_;
    }
    return adv_;
}

CvodeStepper::CvodeStepper(const System& system, const CvodeOptions& options)
    : impl_(std::make_unique<Impl>(system, options)) {}
CvodeStepper::~CvodeStepper() = default;
void CvodeStepper::initialize(const State& initial) { impl_->initialize(initial); }
void CvodeStepper::stepTo(double tOut) { impl_->stepTo(tOut); }
const State& CvodeStepper::getState() const { return impl_->state(); }
const State& CvodeStepper::getAdvancedState() const { return impl_->advanced(); }
const State& CvodeStepper::getLastTrialState() const { return impl_->lastTrial(); }
double CvodeStepper::getTime() const { return impl_->time(); }
CvodeStats CvodeStepper::getStats() const { return impl_->stats(); }

}  // namespace amt
