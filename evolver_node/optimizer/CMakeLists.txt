# The optimisers beside ESP (CoSyNE, CMA-ES) and the face all of them show the evolver:
# ask/tell, explicit seeds, no DDS, no Bullet, no robot words.
add_library(ihu_optimizer STATIC
  cmaes.cpp
  cmaes_per_network.cpp
  cosyne.cpp
  esp_optimizer.cpp
  optimizer.cpp
)
add_library(ihu::optimizer ALIAS ihu_optimizer)
target_link_libraries(ihu_optimizer PUBLIC ihu::esp Eigen3::Eigen)
ihu_warnings(ihu_optimizer)
