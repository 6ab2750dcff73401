// uap_planner_node: the planner process of the DDS closed loop (see uap_dds/nodes.hpp).
#include "uap_dds/nodes.hpp"

int main(int argc, char** argv) { return uap::dds::node_main(uap::dds::NodeRole::planner, argc, argv); }
