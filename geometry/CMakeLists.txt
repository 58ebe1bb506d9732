glassgrind_module(geometry PUBLIC Eigen3::Eigen fmt::fmt)
