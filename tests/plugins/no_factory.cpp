// Contract test: right API version, but no factory symbol.
#include <gridfuse/plugin/api.hpp>

namespace nofactory {
int apiVersion() { return gridfuse::kPluginApiVersion; }
const char* fingerprint() { return gridfuse::kBuildFingerprint; }
}  // namespace nofactory

BOOST_DLL_ALIAS_SECTIONED(nofactory::apiVersion, gridfuse_api_version, gridfuse)
BOOST_DLL_ALIAS_SECTIONED(nofactory::fingerprint, gridfuse_build_fingerprint, gridfuse)
