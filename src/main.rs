/// Counts the heap, for the bench's bytes per fork.
#[global_allocator]
static ALLOCATOR: nhfork::bench::memory::CountingAllocator =
    nhfork::bench::memory::CountingAllocator;

fn main() -> std::process::ExitCode {
    nhfork::cli::main()
}
