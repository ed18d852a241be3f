# Warnings applied to every first-party target. Designated initializers (ParamSpec, PluginInfo,
# Options) leave fields at their defaults on purpose; GCC 12 still warns about that inside nested
# braced lists, so that one warning is off.
function(gridfuse_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                           -Wno-sign-conversion -Wnon-virtual-dtor
                                           -Wno-missing-field-initializers)
endfunction()
