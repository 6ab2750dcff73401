// uap_sim_node: the sim process of the DDS closed loop (see uap_dds/nodes.hpp).
#include "uap_dds/nodes.hpp"

int main(int argc, char** argv) { return uap::dds::node_main(uap::dds::NodeRole::sim, argc, argv); }
