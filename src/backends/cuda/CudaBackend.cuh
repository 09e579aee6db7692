// CudaBackend: Thrust's CUDA system as a backend of SphSolver: cuda vectors, a non-blocking
// policy whose temporary storage (sort, reductions) comes from a cache, so the time loop
// allocates nothing; CUDA events for phase timers.
#pragma once

#include <cstdlib>
#include <stdexcept>

#include <cstddef>
#include <map>
#include <stdexcept>
#include <string>

#include <cub/device/device_radix_sort.cuh>
#include <cub/device/device_reduce.cuh>
#include <cuda_runtime.h>
#include <thrust/system/cuda/execution_policy.h>
#include <thrust/system/cuda/vector.h>

namespace pcisph {

/// Throws std::runtime_error for a failed CUDA call.
inline void cudaCheck(cudaError_t e, const char* what)
{
    if (e != cudaSuccess)
        throw std::runtime_error(std::string("CUDA error in ") + what + ": " + cudaGetErrorString(e));
}

/// Keeps the temporary blocks Thrust asks for and hands them out again by size.
class CachingDeviceAllocator
{
public:
    using value_type = char;

    char* allocate(std::ptrdiff_t bytes)
    {
        auto it = free_.lower_bound(bytes);
        if (it != free_.end())
        {
            char* p = it->second;
            used_[p] = it->first;
            free_.erase(it);
            return p;
        }
        void* p = nullptr;
        cudaCheck(cudaMalloc(&p, std::size_t(bytes)), "cudaMalloc of temporary storage");
        used_[static_cast<char*>(p)] = bytes;
        return static_cast<char*>(p);
    }

    void deallocate(char* p, std::size_t)
    {
        auto it = used_.find(p);
        if (it == used_.end()) return;
        free_.emplace(it->second, p);
        used_.erase(it);
    }

    ~CachingDeviceAllocator()
    {
        for (auto& f : free_) cudaFree(f.second);
    }

private:
    std::multimap<std::ptrdiff_t, char*> free_;
    std::map<char*, std::ptrdiff_t> used_;
};

struct CudaBackend
{
    template <class T> using Vector = thrust::cuda::vector<T>;

    static CachingDeviceAllocator& allocator()
    {
        static CachingDeviceAllocator a;
        return a;
    }
    static auto policy() { return thrust::cuda::par_nosync(allocator()); }
    static void synchronize() { cudaCheck(cudaDeviceSynchronize(), "cudaDeviceSynchronize"); }

    /// After each phase of a step: a failed launch is named by its phase at once. A fault
    /// inside a kernel surfaces at the next synchronisation; with PCISPH_CUDA_CHECK=1 in the
    /// environment every phase synchronises, so the fault is named by the phase that ran it
    /// (slower: for finding where a fault happens).
    static void checkPhase(const char* phase)
    {
        static const bool syncEachPhase = [] {
            const char* v = std::getenv("PCISPH_CUDA_CHECK");
            return v && *v && std::string(v) != "0";
        }();
        cudaError_t e = syncEachPhase ? cudaDeviceSynchronize() : cudaPeekAtLastError();
        if (e == cudaSuccess && syncEachPhase) e = cudaGetLastError();
        if (e != cudaSuccess)
            throw std::runtime_error(std::string("CUDA error in the '") + phase + "' kernels: " +
                                     cudaGetErrorString(e) +
                                     (syncEachPhase ? "" : " (PCISPH_CUDA_CHECK=1 pins it to its phase)"));
    }

    /// keysOut, valuesOut: n pairs of keysIn, valuesIn sorted by key, stable, on the low
    /// keyBits bits of the keys (every key below 2^keyBits): a radix sort of 8 bits a pass,
    /// so a grid of fewer than 2^24 keys needs three passes instead of four.
    static void sortPairs(const unsigned* keysIn, unsigned* keysOut, const int* valuesIn, int* valuesOut, int n,
                          int keyBits)
    {
        std::size_t bytes = 0;
        cudaCheck(cub::DeviceRadixSort::SortPairs(nullptr, bytes, keysIn, keysOut, valuesIn, valuesOut, n, 0, keyBits),
                  "cub::DeviceRadixSort::SortPairs");
        char* temp = allocator().allocate(std::ptrdiff_t(bytes));
        // The storage goes back to the cache at once: the next use is queued behind the sort.
        const cudaError_t e =
            cub::DeviceRadixSort::SortPairs(temp, bytes, keysIn, keysOut, valuesIn, valuesOut, n, 0, keyBits);
        allocator().deallocate(temp, bytes);
        cudaCheck(e, "cub::DeviceRadixSort::SortPairs");
    }

    static std::string description()
    {
        int device = 0;
        cudaDeviceProp prop{};
        if (cudaGetDevice(&device) != cudaSuccess || cudaGetDeviceProperties(&prop, device) != cudaSuccess)
            return "cuda";
        return std::string("cuda (") + prop.name + ")";
    }

    /// The largest of n floats >= 0, reduced on the device and copied to pinned host memory
    /// behind the work queued so far; value() waits for that copy only, so kernels queued
    /// after start() keep the GPU busy while the host waits (the PCISPH convergence test).
    class AsyncMax
    {
    public:
        AsyncMax()
        {
            cudaCheck(cudaMalloc(&deviceResult_, sizeof(float)), "cudaMalloc of a reduction result");
            cudaCheck(cudaMallocHost(&hostResult_, sizeof(float)), "cudaMallocHost of a reduction result");
            cudaCheck(cudaEventCreateWithFlags(&done_, cudaEventDisableTiming), "cudaEventCreate");
        }
        ~AsyncMax()
        {
            cudaFree(temp_);
            cudaFree(deviceResult_);
            cudaFreeHost(hostResult_);
            cudaEventDestroy(done_);
        }
        AsyncMax(const AsyncMax&) = delete;
        AsyncMax& operator=(const AsyncMax&) = delete;

        void start(const float* data, int n)
        {
            if (n <= 0)
            {
                empty_ = true;
                return;
            }
            empty_ = false;
            std::size_t bytes = 0;
            cudaCheck(cub::DeviceReduce::Max(nullptr, bytes, data, deviceResult_, n), "cub::DeviceReduce::Max");
            if (bytes > tempBytes_)
            {
                cudaFree(temp_);
                temp_ = nullptr;
                cudaCheck(cudaMalloc(&temp_, bytes), "cudaMalloc of reduction storage");
                tempBytes_ = bytes;
            }
            cudaCheck(cub::DeviceReduce::Max(temp_, tempBytes_, data, deviceResult_, n), "cub::DeviceReduce::Max");
            cudaCheck(cudaMemcpyAsync(hostResult_, deviceResult_, sizeof(float), cudaMemcpyDeviceToHost),
                      "cudaMemcpyAsync of a reduction result");
            cudaCheck(cudaEventRecord(done_), "cudaEventRecord");
        }
        float value()
        {
            if (empty_) return 0.f;
            cudaCheck(cudaEventSynchronize(done_), "the convergence test's reduction");
            return *hostResult_;
        }

    private:
        float* deviceResult_ = nullptr;
        float* hostResult_ = nullptr;
        void* temp_ = nullptr;
        std::size_t tempBytes_ = 0;
        cudaEvent_t done_{};
        bool empty_ = true;
    };

    class Timer
    {
    public:
        Timer()
        {
            cudaEventCreate(&start_);
            cudaEventCreate(&stop_);
        }
        ~Timer()
        {
            cudaEventDestroy(start_);
            cudaEventDestroy(stop_);
        }
        Timer(const Timer&) = delete;
        Timer& operator=(const Timer&) = delete;
        void start() { cudaEventRecord(start_); }
        double stopMs()
        {
            cudaEventRecord(stop_);
            cudaEventSynchronize(stop_);
            float ms = 0;
            cudaEventElapsedTime(&ms, start_, stop_);
            return ms;
        }

    private:
        cudaEvent_t start_, stop_;
    };
};

} // namespace pcisph
