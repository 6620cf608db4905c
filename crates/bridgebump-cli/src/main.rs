//! `bridgebump` command line: a thin `main` over [`cli`], which parses
//! arguments, calls the library and prints.

mod allocator;
mod cli;

fn main() {
    allocator::tune();
    cli::main();
}
