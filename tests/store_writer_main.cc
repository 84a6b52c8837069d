// Test helper for results_store_test: writes plants 0..N-1 of the test
// sweep (store_test_records.h) into a store, skipping stored ones, as a
// sweep resumes, and prints "stored I" after each commit.
//
//   store_writer STORE PLANTS SOLVES SETTINGS
//
// Exit 0 when all are stored; 1 with a one-line message on stderr on error.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "core/outer/results_store.h"
#include "tests/store_test_records.h"

int main(int argc, char** argv) {
  using namespace fowtccd;
  if (argc != 5) {
    std::fprintf(stderr, "usage: store_writer STORE PLANTS SOLVES SETTINGS\n");
    return 2;
  }
  try {
    const int plants = std::atoi(argv[2]);
    const int solves = std::atoi(argv[3]);
    ResultsStore store = ResultsStore::Open(argv[1], argv[4]);
    for (int i = 0; i < plants; ++i) {
      if (store.HasPlant(store.hash(), testing::StoreTestKey(i))) continue;
      store.PutPlant(store.hash(), testing::StoreTestPlant(i, solves),
                     testing::StoreTestSummary(i));
      std::printf("stored %d\n", i);
      std::fflush(stdout);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
