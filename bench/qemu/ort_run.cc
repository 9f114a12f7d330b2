// ort_run MODEL.onnx RUNS: runs an ONNX model RUNS + 1 times with ONNX Runtime at one intra-op
// thread and every graph optimization, as `egopose bench MODEL.egp --runs RUNS` does with ours.
// onnxruntime-node bundles libonnxruntime.so.1 but no C header, so the few OrtApi entries used
// are called by their index in the function table: the first 102 entries (API version 1) are
// frozen in every release ("End of Version 1 - DO NOT MODIFY ABOVE" in onnxruntime_c_api.h).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

namespace {

struct OrtStatus;
struct OrtEnv;
struct OrtSession;
struct OrtSessionOptions;
struct OrtValue;
struct OrtMemoryInfo;
struct OrtAllocator;
struct OrtTensorTypeAndShapeInfo;
struct OrtTypeInfo;
using Fn = void (*)();
struct OrtApiBase {
  const Fn* (*GetApi)(uint32_t version);  // really const OrtApi*: a table of function pointers
  const char* (*GetVersionString)();
};

// Indices into the version-1 table and the enum values they take.
enum : int {
  kGetErrorMessage = 2,
  kCreateEnv = 3,
  kCreateSession = 7,
  kRun = 9,
  kCreateSessionOptions = 10,
  kSetSessionGraphOptimizationLevel = 23,
  kSetIntraOpNumThreads = 24,
  kSetInterOpNumThreads = 25,
  kSessionGetInputCount = 30,
  kSessionGetOutputCount = 31,
  kSessionGetInputName = 36,
  kSessionGetOutputName = 37,
  kCreateTensorWithDataAsOrtValue = 49,
  kGetTensorMutableData = 51,
  kGetTensorShapeElementCount = 64,
  kGetTensorTypeAndShape = 65,
  kCreateCpuMemoryInfo = 69,
  kGetAllocatorWithDefaultOptions = 78,
  kReleaseEnv = 92,
  kReleaseMemoryInfo = 94,
  kReleaseSession = 95,
  kReleaseValue = 96,
  kReleaseTensorTypeAndShapeInfo = 99,
  kReleaseSessionOptions = 100,
};
constexpr int kLoggingLevelWarning = 2, kEnableAll = 99, kArenaAllocator = 1, kMemTypeDefault = 0, kFloat = 1;

extern "C" const OrtApiBase* OrtGetApiBase();
const Fn* g_api = nullptr;

template <typename Sig>
Sig* api(int index) {
  return reinterpret_cast<Sig*>(g_api[index]);
}

void check(OrtStatus* status, const char* what) {
  if (status == nullptr) return;
  std::fprintf(stderr, "ort_run: %s: %s\n", what, api<const char*(OrtStatus*)>(kGetErrorMessage)(status));
  std::exit(1);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: ort_run MODEL.onnx RUNS\n");
    return 2;
  }
  const int runs = std::atoi(argv[2]);
  g_api = OrtGetApiBase()->GetApi(1);
  if (g_api == nullptr) return 1;

  OrtEnv* env = nullptr;
  check(api<OrtStatus*(int, const char*, OrtEnv**)>(kCreateEnv)(kLoggingLevelWarning, "ort_run", &env), "CreateEnv");
  OrtSessionOptions* options = nullptr;
  check(api<OrtStatus*(OrtSessionOptions**)>(kCreateSessionOptions)(&options), "CreateSessionOptions");
  check(api<OrtStatus*(OrtSessionOptions*, int)>(kSetIntraOpNumThreads)(options, 1), "SetIntraOpNumThreads");
  check(api<OrtStatus*(OrtSessionOptions*, int)>(kSetInterOpNumThreads)(options, 1), "SetInterOpNumThreads");
  check(api<OrtStatus*(OrtSessionOptions*, int)>(kSetSessionGraphOptimizationLevel)(options, kEnableAll),
        "SetSessionGraphOptimizationLevel");
  OrtSession* session = nullptr;
  check(api<OrtStatus*(OrtEnv*, const char*, OrtSessionOptions*, OrtSession**)>(kCreateSession)(env, argv[1], options,
                                                                                                 &session),
        "CreateSession");

  OrtAllocator* allocator = nullptr;
  check(api<OrtStatus*(OrtAllocator**)>(kGetAllocatorWithDefaultOptions)(&allocator), "GetAllocator");
  size_t n_in = 0, n_out = 0;
  check(api<OrtStatus*(OrtSession*, size_t*)>(kSessionGetInputCount)(session, &n_in), "SessionGetInputCount");
  check(api<OrtStatus*(OrtSession*, size_t*)>(kSessionGetOutputCount)(session, &n_out), "SessionGetOutputCount");
  if (n_in != 1) {
    std::fprintf(stderr, "ort_run: expected one input, the model has %zu\n", n_in);
    return 1;
  }
  // The names stay allocated until exit: a handful of bytes.
  char* in_name = nullptr;
  check(api<OrtStatus*(OrtSession*, size_t, OrtAllocator*, char**)>(kSessionGetInputName)(session, 0, allocator, &in_name),
        "SessionGetInputName");
  std::vector<char*> out_names(n_out);
  for (size_t i = 0; i < n_out; ++i) {
    check(api<OrtStatus*(OrtSession*, size_t, OrtAllocator*, char**)>(kSessionGetOutputName)(session, i, allocator,
                                                                                              &out_names[i]),
          "SessionGetOutputName");
  }

  // The network's input, [1,3,S,S] with S from the file name's _256/_384 (the test exports), and
  // the same value distribution `egopose bench` feeds.
  const std::string path = argv[1];
  const int64_t size = path.find("_384") != std::string::npos ? 384 : 256;
  const int64_t shape[4] = {1, 3, size, size};
  std::vector<float> input(static_cast<size_t>(3 * size * size));
  std::mt19937 rng(1234);
  std::uniform_real_distribution<float> dist(-2.0f, 2.5f);
  for (float& v : input) v = dist(rng);
  OrtMemoryInfo* memory = nullptr;
  check(api<OrtStatus*(int, int, OrtMemoryInfo**)>(kCreateCpuMemoryInfo)(kArenaAllocator, kMemTypeDefault, &memory),
        "CreateCpuMemoryInfo");
  OrtValue* in_value = nullptr;
  check(api<OrtStatus*(OrtMemoryInfo*, void*, size_t, const int64_t*, size_t, int, OrtValue**)>(
            kCreateTensorWithDataAsOrtValue)(memory, input.data(), input.size() * sizeof(float), shape, 4, kFloat,
                                             &in_value),
        "CreateTensorWithDataAsOrtValue");

  std::vector<OrtValue*> outputs(n_out, nullptr);
  double checksum = 0;
  size_t out_elements = 0;
  for (int r = 0; r <= runs; ++r) {
    const char* in_names[1] = {in_name};
    check(api<OrtStatus*(OrtSession*, const void*, const char* const*, const OrtValue* const*, size_t, const char* const*,
                         size_t, OrtValue**)>(kRun)(session, nullptr, in_names, &in_value, 1, out_names.data(), n_out,
                                                    outputs.data()),
          "Run");
    if (r == runs) {  // one look at the first output, so the run cannot be optimized away unseen
      OrtTensorTypeAndShapeInfo* info = nullptr;
      check(api<OrtStatus*(OrtValue*, OrtTensorTypeAndShapeInfo**)>(kGetTensorTypeAndShape)(outputs[0], &info),
            "GetTensorTypeAndShape");
      check(api<OrtStatus*(OrtTensorTypeAndShapeInfo*, size_t*)>(kGetTensorShapeElementCount)(info, &out_elements),
            "GetTensorShapeElementCount");
      api<void(OrtTensorTypeAndShapeInfo*)>(kReleaseTensorTypeAndShapeInfo)(info);
      float* data = nullptr;
      check(api<OrtStatus*(OrtValue*, void**)>(kGetTensorMutableData)(outputs[0], reinterpret_cast<void**>(&data)),
            "GetTensorMutableData");
      for (size_t i = 0; i < out_elements; ++i) checksum += data[i];
    }
    for (OrtValue*& v : outputs) {
      api<void(OrtValue*)>(kReleaseValue)(v);
      v = nullptr;
    }
  }
  std::printf("ort %s: %s, %zu outputs, %d runs + 1, output 0 (%s): %zu values, sum %.6g\n",
              OrtGetApiBase()->GetVersionString(), argv[1], n_out, runs, out_names[0], out_elements, checksum);

  api<void(OrtValue*)>(kReleaseValue)(in_value);
  api<void(OrtMemoryInfo*)>(kReleaseMemoryInfo)(memory);
  api<void(OrtSession*)>(kReleaseSession)(session);
  api<void(OrtSessionOptions*)>(kReleaseSessionOptions)(options);
  api<void(OrtEnv*)>(kReleaseEnv)(env);
  return 0;
}
