// Contract test: a plugin that claims another plugin API version. The host must refuse it
// without calling its factory.
#include <boost/dll/alias.hpp>
#include <cstdlib>

namespace bad {
int apiVersion() { return 999; }
const char* fingerprint() { return "whatever"; }
void* info() { std::abort(); }
void* create() { std::abort(); }
}  // namespace bad

BOOST_DLL_ALIAS_SECTIONED(bad::apiVersion, gridfuse_api_version, gridfuse)
BOOST_DLL_ALIAS_SECTIONED(bad::fingerprint, gridfuse_build_fingerprint, gridfuse)
BOOST_DLL_ALIAS_SECTIONED(bad::info, gridfuse_info, gridfuse)
BOOST_DLL_ALIAS_SECTIONED(bad::create, gridfuse_create, gridfuse)
