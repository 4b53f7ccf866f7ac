# nn (learning core): one executable, few translation units (Eigen-heavy headers compile slowly).
motiongen_add_test_module(nn SOURCES test_layers.cpp test_lti.cpp test_models.cpp test_training.cpp)
