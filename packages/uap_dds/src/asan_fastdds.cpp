// AddressSanitizer default options of the binaries that create Fast DDS endpoints (the three node
// processes, the DDS tests and benchmark; not the `uap` binary, whose launcher only spawns them).
//
// Debian's Fast DDS 2.9 (libfastrtps.so.2.9, not instrumented) destroys its RTPSReader /
// RTPSWriter objects with a sized delete whose size is not the allocated type's: every endpoint
// teardown (delete_datareader / delete_datawriter -> ~StatefulReader / ~StatefulWriter) reports
// "new-delete-type-mismatch" inside the library, 35 reports over the uap_dds tests and none in
// this project's code. Only that one check is switched off, only in these binaries; every other
// ASan / UBSan / LSan check stays on, and ASAN_OPTIONS from the environment (ci/sanitize's) still
// applies on top of this default. Without a sanitizer the function is never called.
extern "C" const char* __asan_default_options();
extern "C" const char* __asan_default_options() { return "new_delete_type_mismatch=0"; }
