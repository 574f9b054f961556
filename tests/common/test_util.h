#pragma once
// Test helpers shared by every test: matrix and pose comparison, message-matching throws, the
// shared recorded clouds (skipped loudly when absent).

#include <cmath>
#include <filesystem>
#include <regex>
#include <string>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace testing_util {

inline ::testing::AssertionResult CompareMatrices(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                                  double tol) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) {
    return ::testing::AssertionFailure() << "size " << a.rows() << "x" << a.cols() << " vs "
                                         << b.rows() << "x" << b.cols();
  }
  const double err = (a - b).cwiseAbs().maxCoeff();
  if (err <= tol) return ::testing::AssertionSuccess();
  Eigen::IOFormat f(Eigen::FullPrecision, 0, ", ", "\n", "[", "]");
  return ::testing::AssertionFailure() << "max |a - b| = " << err << " > " << tol << "\na =\n"
                                       << a.format(f) << "\nb =\n" << b.format(f);
}

inline ::testing::AssertionResult IsometryNear(const Eigen::Isometry3d& X1, const Eigen::Isometry3d& X2,
                                               double tol_m, double tol_rad) {
  const double dp = (X1.translation() - X2.translation()).norm();
  const double da = Eigen::AngleAxisd(X1.linear().transpose() * X2.linear()).angle();
  if (dp <= tol_m && da <= tol_rad) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "position differs by " << dp << " m (tol " << tol_m
                                       << "), rotation by " << da << " rad (tol " << tol_rad << ")";
}

// Quaternions equal up to sign.
inline ::testing::AssertionResult QuaternionNear(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b,
                                                 double tol) {
  const double d = std::min((a.coeffs() - b.coeffs()).norm(), (a.coeffs() + b.coeffs()).norm());
  if (d <= tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "quaternions differ by " << d;
}

// The path of a recorded cloud in the shared clouds folder ../shared/data/clouds
// (PRIMGRASP_SHARED_DIR, beside the checkout), by file name; the folder itself for "".
inline std::string SharedCloudPath(const std::string& name) {
  const std::string dir = std::string(PRIMGRASP_SHARED_DIR) + "/data/clouds";
  return name.empty() ? dir : dir + "/" + name;
}

}  // namespace testing_util

// Skips the current test, naming the missing path, when `path` (a shared cloud or its folder)
// does not exist. Use in a test body: GTEST_SKIP returns from the calling function.
#define SKIP_IF_SHARED_ABSENT(path)                               \
  do {                                                            \
    const std::string skip_path_ = (path);                        \
    if (!std::filesystem::exists(skip_path_))                     \
      GTEST_SKIP() << skip_path_ << " is absent (shared clouds)"; \
  } while (0)

// Expects `expr` to throw a std::exception whose what() matches the regex `pattern` (search).
#define EXPECT_THROW_MESSAGE(expr, pattern)                                            \
  do {                                                                                 \
    try {                                                                              \
      expr;                                                                            \
      ADD_FAILURE() << "expected an exception from " #expr;                            \
    } catch (const std::exception& e_) {                                               \
      EXPECT_TRUE(std::regex_search(std::string(e_.what()), std::regex(pattern)))      \
          << "message: " << e_.what() << "\npattern: " << (pattern);                   \
    }                                                                                  \
  } while (0)
