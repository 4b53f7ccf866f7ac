// Downstream consumer: loads a URDF through the installed (or added) motiongen::urdf target and
// runs forward kinematics and a Jacobian. Exit code 0 only if everything worked.
#include <iostream>

#include <motiongen/kinematics/forward_kinematics.hpp>
#include <motiongen/kinematics/jacobian.hpp>
#include <motiongen/kinematics/urdf.hpp>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: consumer <robot.urdf>\n";
    return 2;
  }
  try {
    namespace mk = motiongen::kinematics;
    const mk::Model<double> model = mk::load_urdf_file(argv[1]);
    mk::Data<double> data(model);
    const Eigen::VectorXd q = model.neutral_configuration();
    mk::forward_kinematics(model, data, q);
    Eigen::MatrixXd J(6, model.nq());
    const int tip = model.num_frames() - 1;
    mk::frame_jacobian(model, data, tip, J);
    std::cout << "consumer: loaded '" << model.name() << "' with " << model.nq() << " joints and "
              << model.num_links() << " links; frame '" << model.frame(tip).name << "' at "
              << data.X_W_frame[tip].p.transpose() << ", |J| = " << J.norm() << "\n";
    return model.nq() > 0 && J.allFinite() ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "consumer: " << e.what() << "\n";
    return 1;
  }
}
