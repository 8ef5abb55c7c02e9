/* What a library AMG would cost foampile's pressure solve (issue 24; docs/speed-accuracy.md,
   "Inside a step"): hypre's BoomerAMG as the preconditioner of PCG on a five-point pressure
   matrix of Case II's size at 2.5 mm (126 x 115 cells), its face coefficients 1 in a deposit and
   CONTRAST in the air above it (1/rho's thousandfold jump at the interface), zero-gradient walls
   and a fixed value on the top, reduced by the 3.5 orders of magnitude the last pressure solve of
   a step takes. Prints the mean over 50 solves of the matrix's assembly, the AMG set-up and the
   solve, and the iterations. Outside foampile: Debian's hypre is not among its dependencies.

       apt-get install libhypre-dev
       mpicc -O2 -I/usr/include/hypre hypre_poisson.c -o hypre_poisson -lHYPRE -lm
       ./hypre_poisson [NX NY CONTRAST RELAX_TYPE COARSEN_TYPE AGGRESSIVE_LEVELS]
*/
#include <stdio.h>
#include <stdlib.h>
#include <math.h>
#include <time.h>
#include <mpi.h>
#include "HYPRE.h"
#include "HYPRE_parcsr_ls.h"
#include "HYPRE_IJ_mv.h"
static double cpu(){struct timespec t; clock_gettime(CLOCK_PROCESS_CPUTIME_ID,&t); return t.tv_sec+1e-9*t.tv_nsec;}
int main(int argc,char**argv){
  MPI_Init(&argc,&argv);
  int nx=argc>1?atoi(argv[1]):126, ny=argc>2?atoi(argv[2]):115; int N=nx*ny;
  double contrast=argc>3?atof(argv[3]):1000.0;
  int relax=argc>4?atoi(argv[4]):6; int coarsen=argc>5?atoi(argv[5]):10; int agg=argc>6?atoi(argv[6]):0;
  double *c=malloc(N*sizeof(double));
  // the deposit (coefficient 1): a wedge y < 0.35 (1 - x/0.6) in the box's units; the air above it CONTRAST
  for(int j=0;j<ny;j++)for(int i=0;i<nx;i++){double x=(double)i/nx, y=(double)j/ny; c[j*nx+i]= (y < 0.35*(1-x/0.6)) ? 1.0 : contrast;}
  HYPRE_IJMatrix A; HYPRE_ParCSRMatrix pA; HYPRE_IJVector b,x; HYPRE_ParVector pb,px;
  int reps=50; double tass=0,tset=0,tsol=0; int its=0;
  for(int r=0;r<reps;r++){
  double ta=cpu();
  HYPRE_IJMatrixCreate(MPI_COMM_WORLD,0,N-1,0,N-1,&A); HYPRE_IJMatrixSetObjectType(A,HYPRE_PARCSR);
  int *nnz=malloc(N*sizeof(int)); for(int k=0;k<N;k++)nnz[k]=5; HYPRE_IJMatrixSetRowSizes(A,nnz);
  HYPRE_IJMatrixInitialize(A);
  for(int j=0;j<ny;j++)for(int i=0;i<nx;i++){int k=j*nx+i; int cols[5]; double v[5]; int n=1; double d=0; cols[0]=k;
    int nb[4][2]={{i-1,j},{i+1,j},{i,j-1},{i,j+1}};
    for(int q=0;q<4;q++){int ii=nb[q][0],jj=nb[q][1]; if(jj==ny){ double f=c[k]; d+=2*f; continue;} if(ii<0||ii>=nx||jj<0) continue;
      int m=jj*nx+ii; double f=0.5*(c[k]+c[m]); d+=f; cols[n]=m; v[n]=-f; n++;}
    v[0]=d; HYPRE_IJMatrixSetValues(A,1,&n,&k,cols,v);}
  HYPRE_IJMatrixAssemble(A); HYPRE_IJMatrixGetObject(A,(void**)&pA);
  HYPRE_IJVectorCreate(MPI_COMM_WORLD,0,N-1,&b); HYPRE_IJVectorSetObjectType(b,HYPRE_PARCSR); HYPRE_IJVectorInitialize(b);
  HYPRE_IJVectorCreate(MPI_COMM_WORLD,0,N-1,&x); HYPRE_IJVectorSetObjectType(x,HYPRE_PARCSR); HYPRE_IJVectorInitialize(x);
  srand(1); for(int k=0;k<N;k++){double bv=(rand()/(double)RAND_MAX-0.5)*c[k]; double xv=0; HYPRE_IJVectorSetValues(b,1,&k,&bv); HYPRE_IJVectorSetValues(x,1,&k,&xv);}
  HYPRE_IJVectorAssemble(b); HYPRE_IJVectorGetObject(b,(void**)&pb); HYPRE_IJVectorAssemble(x); HYPRE_IJVectorGetObject(x,(void**)&px);
  free(nnz);
  double ts=cpu(); tass+=ts-ta;
  HYPRE_Solver solver, amg;
  HYPRE_ParCSRPCGCreate(MPI_COMM_WORLD,&solver); HYPRE_PCGSetTol(solver,3e-4); HYPRE_PCGSetMaxIter(solver,100); HYPRE_PCGSetTwoNorm(solver,1);
  HYPRE_BoomerAMGCreate(&amg); HYPRE_BoomerAMGSetCoarsenType(amg,coarsen); HYPRE_BoomerAMGSetInterpType(amg,6); HYPRE_BoomerAMGSetPMaxElmts(amg,4);
  HYPRE_BoomerAMGSetStrongThreshold(amg,0.25); HYPRE_BoomerAMGSetRelaxType(amg,relax); HYPRE_BoomerAMGSetNumSweeps(amg,1);
  HYPRE_BoomerAMGSetAggNumLevels(amg,agg);
  HYPRE_BoomerAMGSetTol(amg,0); HYPRE_BoomerAMGSetMaxIter(amg,1); HYPRE_BoomerAMGSetPrintLevel(amg,0);
  HYPRE_PCGSetPrecond(solver,(HYPRE_PtrToSolverFcn)HYPRE_BoomerAMGSolve,(HYPRE_PtrToSolverFcn)HYPRE_BoomerAMGSetup,amg);
  HYPRE_ParCSRPCGSetup(solver,pA,pb,px);
  double tq=cpu(); tset+=tq-ts;
  HYPRE_ParCSRPCGSolve(solver,pA,pb,px);
  tsol+=cpu()-tq; int it; HYPRE_PCGGetNumIterations(solver,&it); its+=it;
  HYPRE_BoomerAMGDestroy(amg); HYPRE_ParCSRPCGDestroy(solver);
  HYPRE_IJMatrixDestroy(A); HYPRE_IJVectorDestroy(b); HYPRE_IJVectorDestroy(x);
  }
  printf("N %d contrast %g relax %d coarsen %d agg %d: assemble %.2f ms, setup %.2f ms, solve %.2f ms, %.1f its (%.3f ms/it)\n",N,contrast,relax,coarsen,agg,1e3*tass/reps,1e3*tset/reps,1e3*tsol/reps,(double)its/reps,1e3*tsol/its);
  MPI_Finalize(); return 0;}
