# Bullet bridge tests (physics_node/).
ihu_add_test(world_test SOURCES world_test.cpp LIBS ihu::physics)
ihu_add_test(aibo_model_test SOURCES aibo_model_test.cpp LIBS ihu::scripted_motion)
