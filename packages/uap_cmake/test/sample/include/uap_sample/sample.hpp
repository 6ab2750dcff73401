// The sample package's one function (uap_cmake's test).
#pragma once
namespace uap::sample {
int answer();
}
