/* pfcell: command-line program (scene runner to come; see README). */
#include <stdio.h>
#include <string.h>

int main(int argc, char **argv)
{
  if (argc > 1 && strcmp(argv[1], "--version") == 0) {
    printf("pfcell %s\n", PFCELL_VERSION);
    return 0;
  }
  printf("usage: pfcell --version\n");
  return 0;
}
